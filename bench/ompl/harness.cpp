// OMPL side of `cargo xtask bench --peers`: reads a problem exported by
// xtask from a configs/ scenario, runs OMPL's RRT, RRTConnect and RRT* (first
// solution) on it for one seed, and prints one line per run.
//
// Usage: ompl_harness PROBLEM_FILE SEED
//
// Determinism: ompl::RNG::setSeed is called once, before any OMPL object that
// owns an RNG exists, and the rows are built in a fixed order, so a
// (problem, seed) pair gives the same runs in every process. One process per
// seed is how xtask drives it: OMPL seeds every later RNG from one global
// generator, so runs inside one process would depend on what ran before.
//
// Both validity questions are the fieldtree side's: a plane state is valid
// when inside the bounds and inside no obstacle polygon; a motion is valid
// when the straight segment meets no polygon, decided exactly (not sampled).
// The row `discrete` uses OMPL's own DiscreteMotionValidator at its default
// resolution instead, as an OMPL user would out of the box. Arm problems ask
// fieldtree's checker through the fieldtree-capi C ABI (libfieldtree_capi).
//
// The goal is fieldtree's: a node within `goal_region` of the goal whose
// straight motion to the goal is valid ends the search, and the path then ends
// at the goal exactly.

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

extern "C" {
// fieldtree-capi (crates/capi): resolved only when the harness is linked
// with it (arm problems); weak so a plane-only build needs no Rust library.
void *ft_arm_open(const char *scenario, char *error, std::size_t error_len) __attribute__((weak));
int ft_arm_point_valid(const void *checker, const double *q) __attribute__((weak));
int ft_arm_motion_valid(const void *checker, const double *a, const double *b) __attribute__((weak));
void ft_arm_close(void *checker) __attribute__((weak));
}

namespace {

struct Polygon {
    std::vector<double> xy;  // x0 y0 x1 y1 ..., counter-clockwise or clockwise
    double lo[2], hi[2];
};

struct ProblemSpec {
    std::string name, kind, scenario;
    unsigned dimension = 0;
    std::vector<double> lower, upper, start, goal;
    double range = 0, goal_bias = 0, goal_region = 0, rewire_factor = 1.1, time_limit = 10.0;
    unsigned max_iterations = 0, shortcut_attempts = 200;
    std::vector<Polygon> polygons;
};

[[noreturn]] void fail(const std::string &what) {
    std::fprintf(stderr, "ompl_harness: %s\n", what.c_str());
    std::exit(2);
}

std::vector<double> numbers(std::istringstream &in, const std::string &key, std::size_t n) {
    std::vector<double> v(n);
    for (auto &x : v)
        if (!(in >> x)) fail("field " + key + ": expected " + std::to_string(n) + " numbers");
    return v;
}

ProblemSpec read_problem(const std::string &path) {
    std::ifstream file(path);
    if (!file) fail(path + ": cannot open");
    ProblemSpec p;
    std::string line;
    std::getline(file, line);
    if (line != "fieldtree-problem 1") fail(path + ": first line must be 'fieldtree-problem 1'");
    std::size_t polygons = 0;
    while (std::getline(file, line)) {
        std::istringstream in(line);
        std::string key;
        if (!(in >> key)) continue;
        auto one = [&]() { return numbers(in, key, 1)[0]; };
        if (key == "name") in >> p.name;
        else if (key == "kind") in >> p.kind;
        else if (key == "scenario") std::getline(in >> std::ws, p.scenario);
        else if (key == "dimension") p.dimension = static_cast<unsigned>(one());
        else if (key == "lower") p.lower = numbers(in, key, p.dimension);
        else if (key == "upper") p.upper = numbers(in, key, p.dimension);
        else if (key == "start") p.start = numbers(in, key, p.dimension);
        else if (key == "goal") p.goal = numbers(in, key, p.dimension);
        else if (key == "range") p.range = one();
        else if (key == "goal_bias") p.goal_bias = one();
        else if (key == "goal_region") p.goal_region = one();
        else if (key == "rewire_factor") p.rewire_factor = one();
        else if (key == "time_limit") p.time_limit = one();
        else if (key == "max_iterations") p.max_iterations = static_cast<unsigned>(one());
        else if (key == "shortcut_attempts") p.shortcut_attempts = static_cast<unsigned>(one());
        else if (key == "polygons") polygons = static_cast<std::size_t>(one());
        else if (key == "polygon") {
            auto n = static_cast<std::size_t>(one());
            Polygon poly;
            poly.xy = numbers(in, key, 2 * n);
            poly.lo[0] = poly.lo[1] = std::numeric_limits<double>::infinity();
            poly.hi[0] = poly.hi[1] = -std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < n; ++i)
                for (int d = 0; d < 2; ++d) {
                    poly.lo[d] = std::min(poly.lo[d], poly.xy[2 * i + d]);
                    poly.hi[d] = std::max(poly.hi[d], poly.xy[2 * i + d]);
                }
            p.polygons.push_back(std::move(poly));
        } else fail(path + ": unknown field '" + key + "'");
    }
    if (p.dimension == 0 || p.start.size() != p.dimension || p.goal.size() != p.dimension ||
        p.lower.size() != p.dimension || p.upper.size() != p.dimension)
        fail(path + ": dimension, lower, upper, start and goal must all be given");
    if (p.kind == "plane" && (p.dimension != 2 || p.polygons.size() != polygons))
        fail(path + ": a plane problem is 2-D with as many polygon lines as 'polygons' says");
    if (!(p.range > 0) || !(p.goal_region > 0) || p.max_iterations == 0)
        fail(path + ": range, goal_region and max_iterations must be positive");
    return p;
}

// --- exact plane geometry (our own; the fieldtree side is crates/collision) ---

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Inside or on the boundary of a convex polygon, either winding.
bool point_in_polygon(const Polygon &poly, double x, double y) {
    if (x < poly.lo[0] || x > poly.hi[0] || y < poly.lo[1] || y > poly.hi[1]) return false;
    const std::size_t n = poly.xy.size() / 2;
    int sign = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        const double c = cross(poly.xy[2 * j] - poly.xy[2 * i], poly.xy[2 * j + 1] - poly.xy[2 * i + 1],
                               x - poly.xy[2 * i], y - poly.xy[2 * i + 1]);
        const int s = (c > 0) - (c < 0);
        if (s == 0) continue;
        if (sign == 0) sign = s;
        else if (s != sign) return false;
    }
    return true;
}

// Whether closed segments pq and rs share a point.
bool segments_meet(double px, double py, double qx, double qy, double rx, double ry, double sx, double sy) {
    const double d1 = cross(qx - px, qy - py, rx - px, ry - py);
    const double d2 = cross(qx - px, qy - py, sx - px, sy - py);
    const double d3 = cross(sx - rx, sy - ry, px - rx, py - ry);
    const double d4 = cross(sx - rx, sy - ry, qx - rx, qy - ry);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    auto on = [](double ax, double ay, double bx, double by, double cx, double cy, double d) {
        return d == 0 && std::min(ax, bx) <= cx && cx <= std::max(ax, bx) && std::min(ay, by) <= cy &&
               cy <= std::max(ay, by);
    };
    return on(px, py, qx, qy, rx, ry, d1) || on(px, py, qx, qy, sx, sy, d2) || on(rx, ry, sx, sy, px, py, d3) ||
           on(rx, ry, sx, sy, qx, qy, d4);
}

// A segment meets a convex polygon iff an end is inside it or it crosses an edge.
bool segment_hits_polygon(const Polygon &poly, double ax, double ay, double bx, double by) {
    if (std::max(ax, bx) < poly.lo[0] || std::min(ax, bx) > poly.hi[0] || std::max(ay, by) < poly.lo[1] ||
        std::min(ay, by) > poly.hi[1])
        return false;
    if (point_in_polygon(poly, ax, ay) || point_in_polygon(poly, bx, by)) return true;
    const std::size_t n = poly.xy.size() / 2;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        if (segments_meet(ax, ay, bx, by, poly.xy[2 * i], poly.xy[2 * i + 1], poly.xy[2 * j], poly.xy[2 * j + 1]))
            return true;
    }
    return false;
}

const double *values(const ob::State *s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

class PlaneValidity : public ob::StateValidityChecker {
public:
    PlaneValidity(const ob::SpaceInformationPtr &si, const ProblemSpec &p) : ob::StateValidityChecker(si), p_(p) {}
    bool isValid(const ob::State *s) const override {
        if (!si_->satisfiesBounds(s)) return false;
        const double *q = values(s);
        for (const auto &poly : p_.polygons)
            if (point_in_polygon(poly, q[0], q[1])) return false;
        return true;
    }

private:
    const ProblemSpec &p_;
};

class PlaneExactMotion : public ob::MotionValidator {
public:
    PlaneExactMotion(const ob::SpaceInformationPtr &si, const ProblemSpec &p) : ob::MotionValidator(si), p_(p) {}
    bool checkMotion(const ob::State *a, const ob::State *b) const override {
        if (!si_->isValid(b)) {
            ++invalid_;
            return false;
        }
        const double *qa = values(a), *qb = values(b);
        for (const auto &poly : p_.polygons)
            if (segment_hits_polygon(poly, qa[0], qa[1], qb[0], qb[1])) {
                ++invalid_;
                return false;
            }
        ++valid_;
        return true;
    }
    bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override {
        // Only planners that ask for the last valid state use this (none here).
        const bool ok = checkMotion(a, b);
        if (!ok) {
            si_->copyState(last.first, a);
            last.second = 0.0;
        }
        return ok;
    }

private:
    const ProblemSpec &p_;
};

class ArmValidity : public ob::StateValidityChecker {
public:
    ArmValidity(const ob::SpaceInformationPtr &si, const void *checker)
        : ob::StateValidityChecker(si), checker_(checker) {}
    bool isValid(const ob::State *s) const override {
        return si_->satisfiesBounds(s) && ft_arm_point_valid(checker_, values(s)) == 1;
    }

private:
    const void *checker_;
};

class ArmMotion : public ob::MotionValidator {
public:
    ArmMotion(const ob::SpaceInformationPtr &si, const void *checker) : ob::MotionValidator(si), checker_(checker) {}
    bool checkMotion(const ob::State *a, const ob::State *b) const override {
        const bool ok = si_->satisfiesBounds(b) && ft_arm_motion_valid(checker_, values(a), values(b)) == 1;
        ok ? ++valid_ : ++invalid_;
        return ok;
    }
    bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override {
        const bool ok = checkMotion(a, b);
        if (!ok) {
            si_->copyState(last.first, a);
            last.second = 0.0;
        }
        return ok;
    }

private:
    const void *checker_;
};

// fieldtree's goal: within goal_region, and the straight motion to the goal is valid.
class ReachableGoal : public ob::GoalSampleableRegion {
public:
    ReachableGoal(const ob::SpaceInformationPtr &si, const ProblemSpec &p) : ob::GoalSampleableRegion(si), goal_(si) {
        for (unsigned d = 0; d < p.dimension; ++d) goal_->as<ob::RealVectorStateSpace::StateType>()->values[d] = p.goal[d];
        setThreshold(p.goal_region);
    }
    double distanceGoal(const ob::State *s) const override { return si_->distance(s, goal_.get()); }
    bool isSatisfied(const ob::State *s, double *distance) const override {
        const double d = distanceGoal(s);
        if (distance) *distance = d;
        if (d > threshold_) return false;
        return d == 0.0 || si_->checkMotion(s, goal_.get());
    }
    bool isSatisfied(const ob::State *s) const override { return isSatisfied(s, nullptr); }
    void sampleGoal(ob::State *s) const override { si_->copyState(s, goal_.get()); }
    unsigned int maxSampleCount() const override { return 1; }
    const ob::State *state() const { return goal_.get(); }

private:
    ob::ScopedState<> goal_;
};

struct Row {
    std::string planner, validator;
};

// `report`: print the run's line; false for the warm-up pass.
void run_row(const ProblemSpec &p, const Row &row, const void *arm, unsigned long seed, bool report) {
    auto space = std::make_shared<ob::RealVectorStateSpace>(p.dimension);
    ob::RealVectorBounds bounds(p.dimension);
    for (unsigned d = 0; d < p.dimension; ++d) {
        bounds.setLow(d, p.lower[d]);
        bounds.setHigh(d, p.upper[d]);
    }
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    if (p.kind == "arm") {
        si->setStateValidityChecker(std::make_shared<ArmValidity>(si, arm));
        si->setMotionValidator(std::make_shared<ArmMotion>(si, arm));
    } else {
        si->setStateValidityChecker(std::make_shared<PlaneValidity>(si, p));
        if (row.validator == "exact") si->setMotionValidator(std::make_shared<PlaneExactMotion>(si, p));
        // "discrete": SpaceInformation's default DiscreteMotionValidator.
    }
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    for (unsigned d = 0; d < p.dimension; ++d) start[d] = p.start[d];
    pdef->addStartState(start);
    auto goal = std::make_shared<ReachableGoal>(si, p);
    pdef->setGoal(goal);
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    // Any path satisfies it: RRT* returns its first solution.
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    pdef->setOptimizationObjective(objective);

    ob::PlannerPtr planner;
    if (row.planner == "RRT") {
        auto rrt = std::make_shared<og::RRT>(si);
        rrt->setRange(p.range);
        rrt->setGoalBias(p.goal_bias);
        planner = rrt;
    } else if (row.planner == "RRTConnect") {
        auto connect = std::make_shared<og::RRTConnect>(si);
        connect->setRange(p.range);
        planner = connect;
    } else {
        auto star = std::make_shared<og::RRTstar>(si);
        star->setRange(p.range);
        star->setGoalBias(p.goal_bias);
        star->setRewireFactor(p.rewire_factor);
        star->setKNearest(false);  // the radius rule, as fieldtree's RRT*
        planner = star;
    }
    planner->setProblemDefinition(pdef);
    planner->setup();

    unsigned long calls = 0;
    const auto began = std::chrono::steady_clock::now();
    const auto deadline = began + std::chrono::duration<double>(p.time_limit);
    // One evaluation per loop iteration in RRT, RRTConnect and RRT*: MAX_ITER iterations.
    ob::PlannerTerminationCondition ptc([&]() {
        return ++calls > p.max_iterations || std::chrono::steady_clock::now() > deadline;
    });
    const ob::PlannerStatus status = planner->solve(ptc);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();

    if (!report) return;
    const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION;
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    std::printf("run planner=%s validator=%s seed=%lu solved=%d time=%.9f tree=%u iterations=%lu",
                row.planner.c_str(), row.validator.c_str(), seed, solved ? 1 : 0, seconds, data.numVertices(),
                std::min<unsigned long>(calls, p.max_iterations));
    if (solved) {
        auto path = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
        if (si->distance(path->getState(path->getStateCount() - 1), goal->state()) > 0.0)
            path->append(goal->state());
        const double length = path->length();
        og::PathSimplifier simplifier(si);
        const auto s0 = std::chrono::steady_clock::now();
        simplifier.shortcutPath(*path, p.shortcut_attempts, p.shortcut_attempts);
        const double simplify = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
        std::printf(" length=%.9f simplified=%.9f simplify_time=%.9f", length, path->length(), simplify);
    }
    std::printf("\n");
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 3) fail("usage: ompl_harness PROBLEM_FILE SEED");
    char *end = nullptr;
    const unsigned long seed = std::strtoul(argv[2], &end, 10);
    if (!end || *end || seed == 0) fail(std::string("SEED must be a positive integer, got '") + argv[2] + "'");
    // Before any RNG exists; OMPL refuses a seed of 0.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    const ProblemSpec p = read_problem(argv[1]);

    void *arm = nullptr;
    std::vector<Row> rows;
    if (p.kind == "arm") {
        if (!ft_arm_open) fail("arm problem, but the harness was built without libfieldtree_capi");
        char error[1024] = {0};
        arm = ft_arm_open(p.scenario.c_str(), error, sizeof error);
        if (!arm) fail(p.scenario + ": " + error);
        rows = {{"RRT", "fieldtree"}, {"RRTConnect", "fieldtree"}};
    } else if (p.kind == "plane") {
        rows = {{"RRT", "exact"},        {"RRTConnect", "exact"},    {"RRTstar", "exact"},
                {"RRT", "discrete"},     {"RRTConnect", "discrete"}, {"RRTstar", "discrete"}};
    } else fail("kind must be plane or arm, got '" + p.kind + "'");
    // An untimed pass first: fieldtree's runs happen in a warm process, and a
    // fresh one's first solves pay for lazy symbol binding, first-touch pages
    // and cold caches (measured on env_a at range 50, 100 seeds: RRT's median
    // 298 us cold against 219 us after a warm-up). The timed pass draws later
    // numbers from OMPL's seeded generator: still one fixed run per seed.
    for (const auto &row : rows) run_row(p, row, arm, seed, false);
    for (const auto &row : rows) run_row(p, row, arm, seed, true);
    if (arm) ft_arm_close(arm);
    return 0;
}
