//! URDF loading: the C5 file against the DH model, general joints, geometry,
//! and every error the loader reports.

use std::f64::consts::PI;

use fieldtree_kinematics::{Chain, CollisionGeometry, JointKind, KinematicsError, jaka_c5};
use nalgebra::{Matrix3, Matrix4, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Every C5 bound in robots/jaka_c5.urdf is the narrower of the two sources
/// recorded in robots/jaka_c5.md: the JAKA data sheet (degrees) and JAKA's own
/// ROS 2 URDF (jaka_ros2, src/jaka_description/urdf/jaka_c5.urdf, radians).
/// The DH model takes the same limits (it reads them from the URDF).
// 3.14 below is JAKA's published velocity limit, not an approximation of π.
#[allow(clippy::approx_constant)]
#[test]
fn c5_limits_are_the_narrower_of_data_sheet_and_jaka_urdf() {
    let deg = PI / 180.0;
    let data_sheet = [
        (-270.0 * deg, 270.0 * deg),
        (-85.0 * deg, 265.0 * deg),
        (-175.0 * deg, 175.0 * deg),
        (-85.0 * deg, 265.0 * deg),
        (-270.0 * deg, 270.0 * deg),
        (-270.0 * deg, 270.0 * deg),
    ];
    let jaka_urdf = [
        (-6.28, 6.28),
        (-1.48, 4.62),
        (-3.05, 3.05),
        (-1.48, 4.62),
        (-6.28, 6.28),
        (-6.28, 6.28),
    ];
    let (data_sheet_velocity, jaka_urdf_velocity) = (180.0 * deg, 3.14);
    let limits = jaka_c5::joint_limits();
    assert_eq!(limits.len(), 6);
    for (i, limit) in limits.joints().iter().enumerate() {
        let (sheet, jaka) = (data_sheet[i], jaka_urdf[i]);
        // The file stores decimal text; 1e-14 rad absorbs the degree conversion.
        assert!(
            (limit.lower - sheet.0.max(jaka.0)).abs() < 1e-14,
            "joint {}",
            i + 1
        );
        assert!(
            (limit.upper - sheet.1.min(jaka.1)).abs() < 1e-14,
            "joint {}",
            i + 1
        );
        assert_eq!(limit.velocity, data_sheet_velocity.min(jaka_urdf_velocity));
        // Assumptions recorded in robots/jaka_c5.md (JAKA publishes neither).
        assert_eq!(limit.acceleration, 4.0 * PI);
        assert_eq!(limit.jerk, 40.0 * PI);
    }
    assert_eq!(jaka_c5::chain().joint_limits(), &limits);
    assert_eq!(jaka_c5::urdf_chain().unwrap().joint_limits(), &limits);
}

#[test]
fn c5_urdf_and_dh_model_agree_on_every_frame() {
    let from_urdf = jaka_c5::urdf_chain().unwrap();
    let from_dh = jaka_c5::chain();
    assert_eq!(from_urdf.dof(), 6);
    for (u, d) in from_urdf.joints().iter().zip(from_dh.joints()) {
        assert_eq!(u.name, d.name);
        assert_eq!(u.limits, d.limits, "limits of {}", u.name);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut urdf_frames = from_urdf.new_frames();
    let mut dh_frames = from_dh.new_frames();
    let mut worst = 0.0_f64;
    for _ in 0..1000 {
        let q = from_dh.random_configuration(&mut rng);
        from_urdf.forward_kinematics(&q, &mut urdf_frames).unwrap();
        from_dh.forward_kinematics(&q, &mut dh_frames).unwrap();
        for (u, d) in urdf_frames.links().iter().zip(dh_frames.links()) {
            let difference = (u.to_homogeneous() - d.to_homogeneous()).abs().max();
            worst = worst.max(difference);
        }
    }
    println!("largest URDF vs DH matrix entry difference over 1000 configurations: {worst:e}");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn c5_urdf_has_collision_geometry_on_every_link() {
    // Capsules fitted to JAKA's meshes, written as a cylinder between two
    // spheres (robots/jaka_c5.md); radii 17 mm (base cable boss) to 88 mm.
    let chain = jaka_c5::urdf_chain().unwrap();
    for link in chain.links() {
        assert!(
            !link.collision.is_empty(),
            "link {} has no collision shape",
            link.name
        );
        for shape in &link.collision {
            let radius = match shape.geometry {
                CollisionGeometry::Sphere { radius }
                | CollisionGeometry::Cylinder { radius, .. } => radius,
                ref other => panic!("unexpected shape {other:?} on {}", link.name),
            };
            assert!(
                (0.015..=0.09).contains(&radius),
                "radius {radius} on {}",
                link.name
            );
        }
    }
    // The upper-arm tube runs 0.073 m to 0.357 m along x, 0.144 m below the skeleton.
    match chain.links()[2].collision[3].geometry {
        CollisionGeometry::Cylinder { length, radius } => {
            assert!(
                (length - 0.284).abs() < 1e-12 && radius == 0.061,
                "{length} {radius}"
            )
        }
        ref other => panic!("{other:?}"),
    }
}

/// Rotation matrix of URDF rpy, written out as Rz(y) Ry(p) Rx(r).
fn rpy_matrix(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
    let ry = Matrix3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
    let rz = Matrix3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// Rodrigues' formula.
fn axis_angle_matrix(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = axis.normalize();
    let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    Matrix3::identity() + kx * angle.sin() + kx * kx * (1.0 - angle.cos())
}

fn homogeneous(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rotation);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&translation);
    m
}

const MIXED: &str = r#"<robot name="mixed" version="1.2">
  <link name="world"/>
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="b_camera"/>
  <link name="c"/>
  <link name="d"/>
  <link name="side_branch"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.5"/>
    <axis xyz="0 0 2"/>
    <limit lower="-3" upper="3" effort="1" velocity="2" acceleration="5" jerk="50"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0.05 0 0" rpy="-0.4 0.3 1.2"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.1" upper="0.4" effort="1" velocity="0.5"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="b"/><child link="b_camera"/>
    <origin xyz="0 0.1 0" rpy="0.3 0 0"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="b_camera"/><child link="c"/>
    <origin xyz="0.3 0.1 -0.2" rpy="1.0 -0.5 0.25"/>
    <axis xyz="0.3 -0.5 0.8"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.15" rpy="0 0.7 0"/>
  </joint>
  <joint name="branch" type="fixed">
    <parent link="a"/><child link="side_branch"/>
  </joint>
</robot>"#;

/// Fixed joints folded in, rpy origins, non-unit axes, all three moving
/// joint kinds: every link frame against a literal 4×4 product.
#[test]
fn general_chain_matches_literal_matrix_product() {
    let chain = Chain::from_urdf_str(MIXED, Some("world"), Some("d"), None).unwrap();
    let names: Vec<&str> = chain.links().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["world", "base", "a", "b", "b_camera", "c", "d"]);
    let kinds: Vec<JointKind> = chain.joints().iter().map(|j| j.kind).collect();
    assert_eq!(
        kinds,
        [
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Continuous
        ]
    );
    assert_eq!(chain.joints()[0].limits.acceleration, 5.0);
    assert_eq!(chain.joints()[1].limits.acceleration, f64::INFINITY);
    assert_eq!(chain.joints()[0].limits.jerk, 50.0);
    assert_eq!(chain.joints()[1].limits.jerk, f64::INFINITY);
    assert_eq!(
        chain.joint_limits().joints(),
        chain.joints().iter().map(|j| j.limits).collect::<Vec<_>>()
    );
    assert_eq!(chain.joints()[2].limits.lower, f64::NEG_INFINITY);

    let fixed = |xyz: [f64; 3], rpy: [f64; 3]| {
        homogeneous(rpy_matrix(rpy[0], rpy[1], rpy[2]), Vector3::from(xyz))
    };
    let revolute = |axis: [f64; 3], angle: f64| {
        homogeneous(
            axis_angle_matrix(Vector3::from(axis), angle),
            Vector3::zeros(),
        )
    };
    let prismatic = |axis: [f64; 3], s: f64| {
        homogeneous(Matrix3::identity(), Vector3::from(axis).normalize() * s)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let mut frames = chain.new_frames();
    for _ in 0..300 {
        let q = [
            rng.random_range(-3.0..3.0),
            rng.random_range(-0.1..0.4),
            rng.random_range(-PI..PI),
        ];
        chain.forward_kinematics(&q, &mut frames).unwrap();
        let base = fixed([0.1, -0.2, 0.3], [0.1, 0.2, 0.3]);
        let a = base * fixed([0.0, 0.0, 0.2], [0.0, 0.0, 0.5]) * revolute([0.0, 0.0, 2.0], q[0]);
        let b = a * fixed([0.05, 0.0, 0.0], [-0.4, 0.3, 1.2]) * prismatic([1.0, 1.0, 0.0], q[1]);
        let camera = b * fixed([0.0, 0.1, 0.0], [0.3, 0.0, 0.0]);
        let c =
            camera * fixed([0.3, 0.1, -0.2], [1.0, -0.5, 0.25]) * revolute([0.3, -0.5, 0.8], q[2]);
        let d = c * fixed([0.0, 0.0, 0.15], [0.0, 0.7, 0.0]);
        let expected = [Matrix4::identity(), base, a, b, camera, c, d];
        for (i, (got, want)) in frames.links().iter().zip(expected.iter()).enumerate() {
            let error = (got.to_homogeneous() - want).abs().max();
            assert!(error < 1e-12, "link {} off by {error}", names[i]);
        }
    }
}

#[test]
fn chain_between_inner_links() {
    let chain = Chain::from_urdf_str(MIXED, Some("a"), Some("c"), None).unwrap();
    let names: Vec<&str> = chain.links().iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "b_camera", "c"]);
    assert_eq!(chain.dof(), 2);
}

fn load_error(urdf: &str, base: Option<&str>, tip: Option<&str>) -> KinematicsError {
    Chain::from_urdf_str(urdf, base, tip, None).unwrap_err()
}

#[test]
fn branch_without_a_named_tip_is_an_error() {
    let error = load_error(MIXED, None, None);
    assert_eq!(
        error,
        KinematicsError::Branch {
            link: "a".to_string(),
            children: vec!["b".to_string(), "side_branch".to_string()]
        }
    );
}

fn two_link(joint_body: &str) -> String {
    format!(
        r#"<robot name="r"><link name="p"/><link name="c"/><joint name="j" {joint_body}</joint></robot>"#
    )
}

#[test]
fn loader_errors_name_the_culprit() {
    let missing_parent = r#"<robot name="r"><link name="c"/>
      <joint name="j" type="fixed"><parent link="ghost"/><child link="c"/></joint></robot>"#;
    assert_eq!(
        load_error(missing_parent, None, None),
        KinematicsError::MissingLink {
            joint: "j".to_string(),
            role: "parent",
            link: "ghost".to_string()
        }
    );

    let cycle = r#"<robot name="r"><link name="x"/><link name="y"/><link name="root"/>
      <joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>
      <joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint></robot>"#;
    assert!(matches!(
        load_error(cycle, None, None),
        KinematicsError::Cycle { .. }
    ));

    let two_parents = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    assert_eq!(
        load_error(two_parents, None, None),
        KinematicsError::MultipleParents {
            link: "c".to_string(),
            first_joint: "ac".to_string(),
            second_joint: "bc".to_string()
        }
    );

    let floating = two_link(r#"type="floating"><parent link="p"/><child link="c"/>"#);
    assert_eq!(
        load_error(&floating, None, None),
        KinematicsError::UnsupportedJointType {
            joint: "j".to_string(),
            joint_type: "floating".to_string()
        }
    );

    let no_limit =
        two_link(r#"type="revolute"><parent link="p"/><child link="c"/><axis xyz="0 0 1"/>"#);
    assert_eq!(
        load_error(&no_limit, None, None),
        KinematicsError::MissingLimit {
            joint: "j".to_string(),
            joint_type: "revolute"
        }
    );

    let nan_origin =
        two_link(r#"type="fixed"><parent link="p"/><child link="c"/><origin xyz="0 NaN 0"/>"#);
    match load_error(&nan_origin, None, None) {
        KinematicsError::NonFinite {
            owner,
            field,
            value,
        } => {
            assert_eq!((owner.as_str(), field), ("joint j", "origin xyz"));
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }

    let zero_axis =
        two_link(r#"type="continuous"><parent link="p"/><child link="c"/><axis xyz="0 0 0"/>"#);
    assert!(matches!(load_error(&zero_axis, None, None),
        KinematicsError::InvalidValue { ref owner, field: "axis norm", .. } if owner == "joint j"));

    let inverted = two_link(
        r#"type="revolute"><parent link="p"/><child link="c"/><limit lower="1" upper="-1" velocity="1" effort="1"/>"#,
    );
    assert!(matches!(load_error(&inverted, None, None),
        KinematicsError::InvalidValue { field: "lower limit", value, .. } if value == 1.0));

    let mimic = r#"<robot name="r"><link name="p"/><link name="c"/><link name="d"/>
      <joint name="j" type="continuous"><parent link="p"/><child link="c"/></joint>
      <joint name="k" type="continuous"><parent link="c"/><child link="d"/><mimic joint="j"/></joint></robot>"#;
    assert_eq!(
        load_error(mimic, None, None),
        KinematicsError::MimicJoint {
            joint: "k".to_string(),
            mimicked: "j".to_string()
        }
    );

    assert_eq!(
        load_error(MIXED, Some("world"), Some("nowhere")),
        KinematicsError::UnknownLink {
            link: "nowhere".to_string(),
            role: "tip"
        }
    );
    assert_eq!(
        load_error(MIXED, Some("c"), Some("a")),
        KinematicsError::NotConnected {
            base: "c".to_string(),
            tip: "a".to_string()
        }
    );
    let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#;
    assert!(
        matches!(load_error(two_roots, None, None), KinematicsError::SeveralRoots { ref roots } if roots.len() == 2)
    );

    assert!(matches!(
        load_error("<robot name=", None, None),
        KinematicsError::UrdfParse { .. }
    ));
    let missing_file = Chain::from_urdf_file("/nonexistent/robot.urdf", None, None).unwrap_err();
    assert!(
        missing_file.to_string().contains("/nonexistent/robot.urdf"),
        "{missing_file}"
    );
}

#[test]
fn negative_radius_is_named() {
    let urdf = r#"<robot name="r"><link name="p"><collision><geometry><sphere radius="-0.1"/></geometry></collision></link></robot>"#;
    assert_eq!(
        load_error(urdf, None, None),
        KinematicsError::InvalidValue {
            owner: "link p".to_string(),
            field: "sphere radius",
            value: -0.1,
            reason: "must be positive"
        }
    );
}

#[test]
fn primitive_shapes_and_mesh_hulls_come_along() {
    let dir =
        std::env::temp_dir().join(format!("fieldtree-kinematics-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("my_robot/meshes")).unwrap();
    // A unit cube with one vertex pushed inside: the hull must drop it.
    let mut obj = String::new();
    for x in [0.0, 1.0] {
        for y in [0.0, 1.0] {
            for z in [0.0, 1.0] {
                obj.push_str(&format!("v {x} {y} {z}\n"));
            }
        }
    }
    obj.push_str("v 0.5 0.5 0.5\nf 1 2 3\nf 5 6 7\nf 1 5 9\nf 2 4 8\n");
    std::fs::write(dir.join("my_robot/meshes/cube.obj"), obj).unwrap();
    let urdf = r#"<robot name="r">
      <link name="p">
        <collision><origin xyz="0 0 0.5"/><geometry><box size="0.2 0.4 0.6"/></geometry></collision>
        <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
        <collision><geometry><sphere radius="0.07"/></geometry></collision>
        <collision><geometry><capsule radius="0.04" length="0.2"/></geometry></collision>
        <collision><geometry><mesh filename="package://my_robot/meshes/cube.obj" scale="2 1 0.5"/></geometry></collision>
      </link>
    </robot>"#;
    let chain = Chain::from_urdf_str(urdf, None, None, Some(&dir)).unwrap();
    let shapes = &chain.links()[0].collision;
    assert_eq!(shapes.len(), 5);
    assert_eq!(
        shapes[0].geometry.box_half_extents(),
        Some(Vector3::new(0.1, 0.2, 0.3))
    );
    assert_eq!(
        shapes[0].origin.translation.vector,
        Vector3::new(0.0, 0.0, 0.5)
    );
    assert_eq!(
        shapes[1].geometry,
        CollisionGeometry::Cylinder {
            radius: 0.05,
            length: 0.3
        }
    );
    assert_eq!(
        shapes[2].geometry,
        CollisionGeometry::Sphere { radius: 0.07 }
    );
    assert_eq!(
        shapes[3].geometry,
        CollisionGeometry::Capsule {
            radius: 0.04,
            length: 0.2
        }
    );
    match &shapes[4].geometry {
        CollisionGeometry::ConvexMesh {
            vertices,
            triangles,
            ..
        } => {
            assert_eq!(vertices.len(), 8, "the interior vertex is not on the hull");
            assert_eq!(triangles.len(), 12);
            for v in vertices {
                assert!(
                    [0.0, 2.0].contains(&v.x)
                        && [0.0, 1.0].contains(&v.y)
                        && [0.0, 0.5].contains(&v.z),
                    "{v}"
                );
            }
        }
        other => panic!("{other:?}"),
    }

    let missing = urdf.replace("cube.obj", "sphere.obj");
    match Chain::from_urdf_str(&missing, None, None, Some(&dir)).unwrap_err() {
        KinematicsError::Mesh { link, path, .. } => {
            assert_eq!(link, "p");
            assert!(
                path.ends_with("my_robot/meshes/sphere.obj"),
                "{}",
                path.display()
            );
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
