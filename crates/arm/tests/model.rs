//! The C5 model of robots/: its capsules against the issue's table and the
//! old skeleton frames, the checked pairs at the zero pose, and every typed
//! error for bad input.

mod common;

use common::*;
use fieldtree_arm::{ArmError, Diagnosis, JointSpaceChecker, RobotModel, ShapeKind};
use fieldtree_collision::WorldSpec3;
use fieldtree_core::PointValidity;
use fieldtree_planners::{Budget, PlanError, Planner, Problem, Rrt, RrtParams};
use rand::SeedableRng;

#[test]
fn the_urdf_capsules_are_the_fitted_ones() {
    let model = RobotModel::jaka_c5().unwrap();
    let mut found = 0;
    for (link, p0, p1, r) in CAPSULES {
        let hit = model.shapes().iter().any(|s| {
            s.link == link
                && matches!(&s.kind, ShapeKind::Capsule { p0: a, p1: b, radius }
                    if *a == p0 && *b == p1 && *radius == r)
        });
        assert!(
            hit,
            "capsule {p0:?} {p1:?} {r} of link {link} not in the model"
        );
        found += 1;
    }
    assert_eq!(found, 11);
    let disc = model
        .shapes()
        .iter()
        .filter(|s| matches!(s.kind, ShapeKind::Cylinder { .. }))
        .collect::<Vec<_>>();
    assert_eq!(disc.len(), 1);
    match &disc[0].kind {
        ShapeKind::Cylinder {
            pose,
            radius,
            half_length,
        } => {
            assert_eq!((*radius, *half_length), (0.085, 0.02));
            assert_eq!(pose.translation.vector.z, 0.02);
        }
        _ => unreachable!(),
    }
    assert_eq!(model.shapes().len(), 12);
}

/// The old shapes sat on the DH skeleton: each joint axis runs through the
/// link it drives, and the next joint's axis through the same link's far
/// hub. The fitted capsules keep that: every joint axis passes within the
/// radius of a capsule of the link it moves (the hub around the bearing),
/// and of the link before it.
#[test]
fn every_joint_axis_runs_through_the_hubs_it_joins() {
    let model = RobotModel::jaka_c5().unwrap();
    let frames = fk(&[0.0; 6]);
    let axis_meets = |link: usize, joint_link: usize| {
        let o = apply(&frames[joint_link], &[0.0, 0.0, 0.0]);
        let z = apply(&frames[joint_link], &[0.0, 0.0, 1.0]);
        let u: V3 = std::array::from_fn(|k| z[k] - o[k]);
        CAPSULES
            .iter()
            .filter(|c| c.0 == link)
            .any(|(l, p0, p1, r)| {
                (0..=100).any(|i| {
                    let t = i as f64 / 100.0;
                    let p = apply(
                        &frames[*l],
                        &std::array::from_fn(|k| p0[k] + t * (p1[k] - p0[k])),
                    );
                    let w: V3 = std::array::from_fn(|k| p[k] - o[k]);
                    let along = w[0] * u[0] + w[1] * u[1] + w[2] * u[2];
                    let off: f64 = (0..3).map(|k| (w[k] - along * u[k]).powi(2)).sum::<f64>();
                    off.sqrt() < *r
                })
            })
    };
    for joint in 1..=6 {
        assert!(
            axis_meets(joint, joint),
            "joint {joint} axis misses link{joint}"
        );
        assert!(
            axis_meets(joint - 1, joint) || joint - 1 == 0,
            "joint {joint} axis misses link{}",
            joint - 1
        );
    }
    // Joint 1's axis is the base's: through the disc's centre by construction.
    assert_eq!(model.checked_pairs().len(), 13);
}

#[test]
fn all_thirteen_checked_pairs_are_apart_at_the_zero_pose() {
    let model = RobotModel::jaka_c5().unwrap();
    let names: Vec<(String, String)> = model
        .checked_pairs()
        .iter()
        .map(|&(a, b)| (model.link_name(a).into(), model.link_name(b).into()))
        .collect();
    assert_eq!(names.len(), 13);
    for (a, b) in &names {
        let (a, b) = (a.as_str(), b.as_str());
        assert!(!matches!(
            (a, b),
            ("base_link", "link1")
                | ("link1", "link2")
                | ("link1", "link4")
                | ("link2", "link3")
                | ("link3", "link4")
                | ("link4", "link5")
                | ("link4", "link6")
                | ("link5", "link6")
        ));
    }
    let empty: WorldSpec3 =
        toml::from_str("bounds = { min = [-2.0, -2.0, -2.0], max = [2.0, 2.0, 2.0] }").unwrap();
    let c5 = JointSpaceChecker::jaka_c5(&empty).unwrap();
    let mut d = fieldtree_arm::Distances::default();
    c5.distances_fast(&[0.0; 6], &mut d).unwrap();
    let shapes = c5.model().shapes();
    let mut per_link = std::collections::BTreeMap::new();
    for (p, (a, b)) in c5.shape_pairs().enumerate() {
        let key = (shapes[a].link, shapes[b].link);
        let e = per_link.entry(key).or_insert(f64::INFINITY);
        *e = f64::min(*e, d.pair(p));
    }
    assert_eq!(per_link.len(), 13);
    for (&(a, b), &dist) in &per_link {
        assert!(dist > 0.0, "{a}-{b} at {dist}");
    }
    // The issue's figures: base–link2 0.9 mm, link3–link5 4.7 mm.
    assert!(
        (per_link[&(0, 2)] - 0.0009).abs() < 1e-4,
        "{}",
        per_link[&(0, 2)]
    );
    assert!(
        (per_link[&(3, 5)] - 0.0047).abs() < 1e-4,
        "{}",
        per_link[&(3, 5)]
    );
    assert!(c5.point_valid(&[0.0; 6]));
    // And the oracle agrees.
    assert!(min_distance(&[0.0; 6], &[]).0 > 0.0);
}

const ONE_LINK: &str = r#"<robot name="r">
  <link name="a"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 0 0.3"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>"#;

#[test]
fn bad_input_is_a_typed_error_with_names_and_values() {
    let no_shape = ONE_LINK.replace(
        r#"<link name="b"><collision><origin xyz="0 0 0.3"/><geometry><sphere radius="0.05"/></geometry></collision></link>"#,
        r#"<link name="b"/>"#,
    );
    let e = RobotModel::from_urdf_srdf_str(&no_shape, "r.urdf", "<robot/>", "r.srdf", None, None)
        .unwrap_err();
    assert_eq!(
        e,
        ArmError::NoCollisionShape {
            file: "r.urdf".into(),
            link: "b".into()
        }
    );

    let srdf =
        "<robot>\n  <disable_collisions link1=\"a\" link2=\"elbow\" reason=\"Never\"/>\n</robot>";
    let e =
        RobotModel::from_urdf_srdf_str(ONE_LINK, "r.urdf", srdf, "r.srdf", None, None).unwrap_err();
    assert_eq!(
        e,
        ArmError::UnknownLink {
            file: "r.srdf".into(),
            line: 2,
            attribute: "link2",
            link: "elbow".into()
        }
    );
    let e = RobotModel::from_urdf_srdf_str(
        ONE_LINK,
        "r.urdf",
        "<disable_collisions link1=\"a\"/>",
        "r.srdf",
        None,
        None,
    )
    .unwrap_err();
    assert!(matches!(e, ArmError::Srdf { line: 1, .. }), "{e}");

    // An obstacle through the C5's base disc.
    let world: WorldSpec3 = toml::from_str(
        r#"bounds = { min = [-1.0, -1.0, -1.0], max = [1.0, 1.0, 1.0] }
        [[obstacles]]
        shape = "box"
        min = [0.05, -0.05, 0.0]
        max = [0.2, 0.05, 0.03]
        label = "crate""#,
    )
    .unwrap();
    match JointSpaceChecker::jaka_c5(&world).unwrap_err() {
        ArmError::ObstacleOverlapsBase { obstacle, link, .. } => {
            assert_eq!((obstacle.as_str(), link.as_str()), ("crate", "base_link"))
        }
        other => panic!("{other}"),
    }

    // A start in collision, and one outside limits.
    let c5 = JointSpaceChecker::jaka_c5(&scene()).unwrap();
    let e = c5.check_configuration("start", &[0.0; 6]).unwrap_err();
    match &e {
        ArmError::InvalidConfiguration {
            role,
            problem: Diagnosis::ObstacleContact { link, obstacle, .. },
            ..
        } => {
            assert_eq!(role, "start");
            assert!(link.starts_with("link"), "{link}");
            assert!(obstacle.starts_with("barrier"), "{obstacle}");
        }
        other => panic!("{other}"),
    }
    let far = [0.0, 5.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(
        c5.diagnose(&far),
        Some(Diagnosis::OutsideLimits {
            joint: "joint2".into(),
            value: 5.0,
            bound: "upper",
            // The narrower of the data sheet's 265° (4.625 rad) and JAKA's
            // URDF's 4.62 rad (robots/jaka_c5.md).
            limit: 4.62,
        })
    );
    assert!(matches!(
        c5.diagnose(&[f64::NAN; 6]),
        Some(Diagnosis::NotFinite { .. })
    ));
    assert!(!c5.point_valid(&[f64::NAN; 6]));
    // The planner contract says so too.
    let rrt = Rrt::new(RrtParams {
        step: 0.2,
        goal_sample_rate: 0.1,
        goal_region: 0.3,
    })
    .unwrap();
    let problem = Problem::new(&c5, [0.0; 6], [0.0, 1.5, 0.0, 0.0, 0.0, 0.0]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    assert!(matches!(
        rrt.solve(&problem, &mut rng, &Budget::iterations(10)),
        Err(PlanError::InvalidStart { .. })
    ));
}

#[test]
fn a_generic_urdf_robot_takes_the_generic_path() {
    let model =
        RobotModel::from_urdf_srdf_str(ONE_LINK, "r.urdf", "<robot/>", "r.srdf", None, None)
            .unwrap();
    let world: WorldSpec3 = toml::from_str(
        r#"bounds = { min = [-1.0, -1.0, -1.0], max = [1.0, 1.0, 1.0] }
        [[obstacles]]
        shape = "box"
        min = [-0.1, 0.2, 0.2]
        max = [0.1, 0.4, 0.5]
        label = "block""#,
    )
    .unwrap();
    let checker = JointSpaceChecker::<1>::new(model, &world).unwrap();
    assert!(!checker.has_fast_path());
    // The sphere at 0.4 m from the axis swings about x into the block at +y.
    assert!(checker.point_valid(&[0.0]));
    assert!(!checker.point_valid(&[-0.9]));
    assert!(!fieldtree_core::MotionValidity::motion_valid(
        &checker,
        &[0.0],
        &[-0.9]
    ));
    assert!(fieldtree_core::MotionValidity::motion_valid(
        &checker,
        &[0.0],
        &[0.9]
    ));
}
