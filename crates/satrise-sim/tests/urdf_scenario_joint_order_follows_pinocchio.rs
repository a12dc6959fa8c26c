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
