//! `plant.joint_order = "pinocchio"` in a scenario orders a URDF plant's joints as Pinocchio
//! does (children by joint name); the default keeps the file's order; other values are
//! refused naming the key.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

use satrise_sim::any_plant::AnyPlant;
use satrise_sim::scenario::PlantSpec;

/// A base with two arms whose joints are listed against name order.
const FORK: &str = r#"<robot name="fork">
  <link name="base"/>
  <link name="right"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="left"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="z_right" type="continuous"><parent link="base"/><child link="right"/><axis xyz="0 0 1"/></joint>
  <joint name="a_left" type="continuous"><parent link="base"/><child link="left"/><axis xyz="0 1 0"/></joint>
</robot>"#;

fn names(toml_plant: &str, dir: &std::path::Path) -> Vec<String> {
    let spec: PlantSpec = toml::from_str(toml_plant).unwrap();
    match spec.build(dir).unwrap() {
        AnyPlant::Urdf(p) => p.model().joint_names().to_vec(),
        _ => panic!("not a URDF plant"),
    }
}

#[test]
fn joint_order_key_selects_pinocchio_order() {
    let dir = std::env::temp_dir().join(format!("satrise-joint-order-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("fork.urdf"), FORK).unwrap();
    let file_order = names("kind = \"urdf\"\npath = \"fork.urdf\"\n", &dir);
    let pinocchio = names(
        "kind = \"urdf\"\npath = \"fork.urdf\"\njoint_order = \"pinocchio\"\n",
        &dir,
    );
    let explicit = names(
        "kind = \"urdf\"\npath = \"fork.urdf\"\njoint_order = \"urdf\"\n",
        &dir,
    );
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(file_order, ["z_right", "a_left"]);
    assert_eq!(explicit, file_order);
    assert_eq!(pinocchio, ["a_left", "z_right"]);
    let err = toml::from_str::<PlantSpec>(
        "kind = \"urdf\"\npath = \"fork.urdf\"\njoint_order = \"alphabetical\"\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("alphabetical") && err.contains("pinocchio"),
        "{err}"
    );
}

/// `plant.accept_indefinite_inertia = true` loads a link whose inertia is indefinite (as
/// Pinocchio does) and `satrise run` prints the loader's warning; without the key the scenario
/// is refused naming the link.
#[test]
fn accept_indefinite_inertia_key_loads_with_a_printed_warning() {
    let dir = std::env::temp_dir().join(format!("satrise-indefinite-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // ixx = -0.05 breaks the triangle inequality on the moving link "left".
    let xml = FORK.replacen(
        "<inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n  <joint",
        "<inertia ixx=\"-0.05\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>\n  <joint",
        1,
    );
    assert_ne!(xml, FORK);
    std::fs::write(dir.join("fork.urdf"), &xml).unwrap();
    let refused: PlantSpec = toml::from_str("kind = \"urdf\"\npath = \"fork.urdf\"\n").unwrap();
    let err = refused.build(&dir).unwrap_err().to_string();
    assert!(err.contains("left"), "{err}");

    // The default scenario (two joints) on this robot, for 10 ms.
    let default = include_str!("../scenarios/default.toml");
    let plant_line = default
        .lines()
        .find(|l| l.starts_with("kind = \"two_link\""))
        .unwrap();
    let scenario = default
        .replacen(
            plant_line,
            "kind = \"urdf\"\npath = \"fork.urdf\"\naccept_indefinite_inertia = true",
            1,
        )
        .replacen("duration = 20.0", "duration = 0.01", 1);
    assert!(scenario.contains("duration = 0.01"));
    std::fs::write(dir.join("s.toml"), scenario).unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = satrise_sim::cli::main_with(
        [
            "run".to_string(),
            dir.join("s.toml").display().to_string(),
            "--out".into(),
            dir.join("out").display().to_string(),
        ],
        &mut out,
        &mut err,
    );
    let err = String::from_utf8_lossy(&err).to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning:") && err.contains("left"), "{err}");
}
