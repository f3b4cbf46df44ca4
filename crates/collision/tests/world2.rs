//! 2-D world queries checked against brute-force references.

use fieldtree_collision::{
    Clearance, MotionValidity, ObstacleSpec2, PointValidity, PotentialField, RepulsionSource,
    RepulsiveField, World2, WorldSpec2,
};
use proptest::prelude::*;

fn world(toml_text: &str) -> World2 {
    toml::from_str::<WorldSpec2>(toml_text)
        .unwrap()
        .build()
        .unwrap()
}

fn triangle_and_rotated_square() -> World2 {
    world(
        r#"
        bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
        [[obstacles]]
        shape = "convex_polygon"
        vertices = [[20.0, 20.0], [50.0, 25.0], [30.0, 55.0]]
        [[obstacles]]
        shape = "rotated_rect"
        center = [70.0, 70.0]
        size = [20.0, 10.0]
        angle_deg = 30.0
        "#,
    )
}

/// Point-in-polygon by the winding of each edge, written independently of
/// the half-plane form the world uses.
fn inside_reference(vertices: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = vertices.len();
    let signs: Vec<f64> = (0..n)
        .map(|i| {
            let a = vertices[i];
            let b = vertices[(i + 1) % n];
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        })
        .collect();
    signs.iter().all(|s| *s >= 0.0) || signs.iter().all(|s| *s <= 0.0)
}

fn reference_segment_hits(w: &World2, a: [f64; 2], b: [f64; 2]) -> bool {
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let steps = (len / 0.01).ceil().max(1.0) as usize;
    (0..=steps).any(|k| {
        let t = k as f64 / steps as f64;
        let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        w.obstacles()
            .iter()
            .any(|o| inside_reference(o.vertices(), p))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn segment_validity_matches_a_dense_reference(
        ax in 0.0..100.0f64, ay in 0.0..100.0f64, bx in 0.0..100.0f64, by in 0.0..100.0f64,
    ) {
        let w = triangle_and_rotated_square();
        let exact_hit = !w.motion_valid(&[ax, ay], &[bx, by]);
        let sampled_hit = reference_segment_hits(&w, [ax, ay], [bx, by]);
        // Sampling can miss a clipped corner thinner than its spacing, never
        // the reverse: a sampled hit is a real hit.
        if sampled_hit {
            prop_assert!(exact_hit);
        }
        if exact_hit && !sampled_hit {
            let clearance = w.motion_clearance(&[ax, ay], &[bx, by]);
            prop_assert_eq!(clearance, 0.0);
        }
    }

    #[test]
    fn point_validity_matches_the_reference(x in 0.0..100.0f64, y in 0.0..100.0f64) {
        let w = triangle_and_rotated_square();
        let inside = w.obstacles().iter().any(|o| inside_reference(o.vertices(), [x, y]));
        prop_assert_eq!(w.point_valid(&[x, y]), !inside);
    }

    #[test]
    fn clearance_is_the_minimum_over_boundary_samples(x in 0.0..100.0f64, y in 0.0..100.0f64) {
        let w = triangle_and_rotated_square();
        prop_assume!(w.point_valid(&[x, y]));
        let mut brute = f64::INFINITY;
        for o in w.obstacles() {
            let v = o.vertices();
            for i in 0..v.len() {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                for k in 0..=2000 {
                    let t = k as f64 / 2000.0;
                    let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                    brute = brute.min(((p[0] - x).powi(2) + (p[1] - y).powi(2)).sqrt());
                }
            }
        }
        let c = w.clearance(&[x, y]);
        prop_assert!(c <= brute + 1e-9 && c >= brute - 0.05, "clearance {} brute {}", c, brute);
    }
}

#[test]
fn touching_a_corner_is_a_collision() {
    let w = world(
        r#"
        bounds = { min = [0.0, 0.0], max = [10.0, 10.0] }
        [[obstacles]]
        shape = "rect"
        min = [4.0, 4.0]
        max = [6.0, 6.0]
        "#,
    );
    assert!(!w.motion_valid(&[2.0, 2.0], &[4.0, 4.0]));
    assert!(!w.motion_valid(&[2.0, 6.0], &[8.0, 6.0]), "grazing an edge");
    assert!(w.motion_valid(&[2.0, 6.000001], &[8.0, 6.000001]));
    assert!(!w.point_valid(&[11.0, 5.0]), "outside the bounds");
    assert!(
        !w.motion_valid(&[1.0, 1.0], &[1.0, 11.0]),
        "leaving the bounds"
    );
}

#[test]
fn nearest_obstacle_names_the_obstacle_and_its_boundary_point() {
    let w = triangle_and_rotated_square();
    let n = w.nearest_obstacle(&[10.0, 20.0]).unwrap();
    assert_eq!(n.id, 0);
    assert!(!n.inside);
    assert!((n.point[0] - 20.0).abs() < 1e-9 && (n.point[1] - 20.0).abs() < 1e-9);
    assert!((n.distance - 10.0).abs() < 1e-9);
    let inside = w.nearest_obstacle(&[70.0, 70.0]).unwrap();
    assert_eq!((inside.id, inside.inside, inside.distance), (1, true, 0.0));
}

#[test]
fn surface_repulsion_points_away_from_the_nearest_boundary() {
    let w = world(
        r#"
        bounds = { min = [0.0, 0.0], max = [1000.0, 1000.0] }
        [[obstacles]]
        shape = "rect"
        min = [100.0, 400.0]
        max = [900.0, 600.0]
        "#,
    );
    let field = RepulsiveField {
        source: RepulsionSource::Surface,
        gain: 1.5,
        influence: 120.0,
        unit: 100.0,
    };
    // Beside the long flank, far from the centre: the surface field acts...
    let r = w.repulsion(&[200.0, 650.0], &field);
    assert_eq!(r.acting, 1);
    assert!(r.force[1] > 0.0 && r.force[0].abs() < 1e-12);
    assert!((r.closest - 50.0).abs() < 1e-9);
    // ...the paper's centre field does not (the centre is 305 px away, inside `a` = 412 px,
    // so it does act, but pushes along the diagonal from the centre instead).
    let centre = RepulsiveField {
        source: RepulsionSource::Centre,
        ..field
    };
    let rc = w.repulsion(&[200.0, 650.0], &centre);
    assert!(
        rc.force[0] < 0.0,
        "centre field pushes away from (500, 500)"
    );
    // Beyond the influence distance nothing acts.
    assert_eq!(w.repulsion(&[500.0, 800.0], &field).acting, 0);
    // Inside, the push leads out through the nearest edge.
    let inside = w.repulsion(&[500.0, 590.0], &field);
    assert!(inside.force[1] > 0.0 && inside.closest == 0.0);
}

#[test]
fn occupancy_is_total_area_over_bounds_area() {
    let w = world(
        r#"
        bounds = { min = [0.0, 0.0], max = [10.0, 10.0] }
        [[obstacles]]
        shape = "rect"
        min = [0.0, 0.0]
        max = [5.0, 2.0]
        [[obstacles]]
        shape = "convex_polygon"
        vertices = [[6.0, 6.0], [8.0, 6.0], [6.0, 8.0]]
        "#,
    );
    assert!((w.occupancy() - 0.12).abs() < 1e-12);
}

fn build_error(obstacle: &str) -> String {
    let text =
        format!("bounds = {{ min = [0.0, 0.0], max = [10.0, 10.0] }}\n[[obstacles]]\n{obstacle}");
    match toml::from_str::<WorldSpec2>(&text) {
        Err(e) => e.to_string(),
        Ok(spec) => spec.build().map(|_| ()).unwrap_err().to_string(),
    }
}

#[test]
fn bad_obstacles_are_rejected_with_field_and_value() {
    let cases = [
        (
            "shape = \"rect\"\nmin = [1.0, 1.0]\nmax = [1.0, 3.0]",
            "obstacles[0]",
            "zero area",
        ),
        (
            "shape = \"convex_polygon\"\nvertices = [[1.0, 1.0], [2.0, 1.0]]",
            "obstacles[0].vertices",
            "at least three",
        ),
        (
            "shape = \"convex_polygon\"\nvertices = [[1.0, 1.0], [5.0, 1.0], [3.0, 2.0], [5.0, 5.0], [1.0, 5.0]]",
            "obstacles[0].vertices",
            "not strictly convex",
        ),
        (
            "shape = \"convex_polygon\"\nvertices = [[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]",
            "obstacles[0].vertices",
            "zero area",
        ),
        (
            "shape = \"convex_polygon\"\nvertices = [[5.0, 0.0], [2.0, 9.0], [9.0, 3.0], [1.0, 3.0], [8.0, 9.0]]",
            "obstacles[0].vertices",
            "crosses itself",
        ),
        (
            "shape = \"rect\"\nmin = [20.0, 20.0]\nmax = [30.0, 30.0]",
            "obstacles[0]",
            "wholly outside",
        ),
        (
            "shape = \"rect\"\nmin = [nan, 1.0]\nmax = [3.0, 3.0]",
            "obstacles[0].min",
            "finite",
        ),
        (
            "shape = \"rotated_rect\"\ncenter = [5.0, 5.0]\nsize = [-1.0, 2.0]\nangle_deg = 10.0",
            "obstacles[0].size",
            "positive",
        ),
        (
            "shape = \"rotated_rect\"\ncenter = [5.0, 5.0]\nsize = [1.0, 2.0]\nangle_deg = inf",
            "obstacles[0].angle_deg",
            "finite",
        ),
    ];
    for (obstacle, field, reason) in cases {
        let e = build_error(obstacle);
        assert!(e.starts_with(field), "{obstacle}\n→ {e}");
        assert!(e.contains(reason), "{obstacle}\n→ {e}");
    }
}

#[test]
fn unknown_shapes_and_keys_are_rejected_by_the_parser() {
    let e = build_error("shape = \"circle\"\ncenter = [1.0, 1.0]");
    assert!(e.contains("circle"), "{e}");
    let e = build_error("shape = \"rect\"\nmin = [1.0, 1.0]\nmax = [2.0, 2.0]\ncolour = \"red\"");
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn either_winding_order_builds_the_same_polygon() {
    let ccw = ObstacleSpec2::ConvexPolygon {
        vertices: vec![[1.0, 1.0], [4.0, 1.0], [2.0, 4.0]],
        label: None,
    };
    let cw = ObstacleSpec2::ConvexPolygon {
        vertices: vec![[2.0, 4.0], [4.0, 1.0], [1.0, 1.0]],
        label: Some("tri".into()),
    };
    let bounds = fieldtree_collision::BoundsSpec2 {
        min: [0.0, 0.0],
        max: [5.0, 5.0],
    };
    let a = WorldSpec2 {
        bounds,
        obstacles: vec![ccw],
    }
    .build()
    .unwrap();
    let b = WorldSpec2 {
        bounds,
        obstacles: vec![cw],
    }
    .build()
    .unwrap();
    assert_eq!(a.obstacles()[0].vertices(), b.obstacles()[0].vertices());
    assert_eq!(b.obstacle_names(), ["tri"]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// The hand-written half-plane projection against parry's.
    #[test]
    fn nearest_boundary_point_matches_parry(x in -10.0..110.0f64, y in -10.0..110.0f64) {
        use fieldtree_collision::ConvexObstacle;
        use parry2d_f64::math::{Pose, Vector};
        use parry2d_f64::query::PointQuery;
        let w = triangle_and_rotated_square();
        for o in w.obstacles() {
            let (ours, inside) = o.nearest_boundary_point(&[x, y]);
            let theirs = o.shape().project_point(&Pose::IDENTITY, Vector::new(x, y), false);
            prop_assert_eq!(inside, theirs.is_inside);
            let d_ours = ((ours[0] - x).powi(2) + (ours[1] - y).powi(2)).sqrt();
            let d_theirs = ((theirs.point.x - x).powi(2) + (theirs.point.y - y).powi(2)).sqrt();
            prop_assert!((d_ours - d_theirs).abs() < 1e-9, "{} vs {}", d_ours, d_theirs);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The separating-axis segment test against parry's segment–polygon
    /// distance, on segments aimed at the obstacles' vertices and edges so
    /// that near misses and grazes are common: a segment parry finds apart
    /// must be free, one it finds crossing must be blocked, and only within
    /// 1e-9 of touching may the two differ.
    #[test]
    fn segment_test_matches_parry(
        obstacle in 0..2usize, corner in 0..4usize, along in 0.0..1.0f64,
        offset in -0.5..0.5f64, angle in 0.0..std::f64::consts::TAU, length in 0.0..60.0f64,
        back in 0.0..1.0f64,
    ) {
        use fieldtree_collision::ConvexObstacle;
        use parry2d_f64::math::{Pose, Vector};
        use parry2d_f64::shape::Segment;
        let w = triangle_and_rotated_square();
        let o = &w.obstacles()[obstacle];
        let v = o.vertices();
        let (p, q) = (v[corner % v.len()], v[(corner + 1) % v.len()]);
        // A point on an edge, nudged off it by up to half a unit.
        let (ex, ey) = (q[0] - p[0], q[1] - p[1]);
        let norm = (ex * ex + ey * ey).sqrt();
        let target = [
            p[0] + along * ex + offset * ey / norm,
            p[1] + along * ey - offset * ex / norm,
        ];
        let (dx, dy) = (angle.cos() * length, angle.sin() * length);
        let a = [target[0] - back * dx, target[1] - back * dy];
        let b = [target[0] + (1.0 - back) * dx, target[1] + (1.0 - back) * dy];
        let ours = o.intersects_segment(&a, &b);
        let segment = Segment::new(Vector::new(a[0], a[1]), Vector::new(b[0], b[1]));
        let apart = parry2d_f64::query::distance(&Pose::IDENTITY, &segment, &Pose::IDENTITY, o.shape())
            .expect("parry measures segment-polygon distance")
            .distance;
        if apart > 1e-9 {
            prop_assert!(!ours, "parry: {apart} apart; ours: touching ({a:?}-{b:?})");
        } else if apart == 0.0 {
            let touching = parry2d_f64::query::intersection_test(
                &Pose::IDENTITY, &segment, &Pose::IDENTITY, o.shape(),
            )
            .expect("parry tests segment-polygon intersection")
            .intersecting;
            prop_assert!(!touching || ours, "parry: crossing; ours: apart ({a:?}-{b:?})");
        }
    }
}
