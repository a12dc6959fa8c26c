//! Prints the synthetic serial arm's URDF (`satrise_sim::robot::synthetic::serial_arm_urdf`),
//! e.g. to load the same robot in Pinocchio or MuJoCo: `cargo run --example
//! print_synthetic_arm -- 7 > arm7.urdf`.

fn main() {
    let dof = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(7);
    print!("{}", satrise::sim::robot::synthetic::serial_arm_urdf(dof));
}
