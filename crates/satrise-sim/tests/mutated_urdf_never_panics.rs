//! Truncated, byte-corrupted and tag/attribute-mangled URDFs give `Ok` or `Err`, never a
//! panic; whatever loads can be run.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

mod robot_support;

use nalgebra::DVector;
use proptest::prelude::*;
use robot_support::{TWO_LINK, random_tree, tree_urdf};
use satrise_sim::plant::Plant;
use satrise_sim::robot::{ModelOptions, UrdfPlant};

#[derive(Clone, Debug)]
enum Mutation {
    Truncate(usize),
    Replace(usize, u8),
    DeleteTag(usize),
    SwapTags(usize, usize),
    DeleteAttribute(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Replace(i, b)),
        any::<usize>().prop_map(Mutation::DeleteTag),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapTags(a, b)),
        any::<usize>().prop_map(Mutation::DeleteAttribute),
    ]
}

/// Byte ranges of the `<...>` tags.
fn tags(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &b) in s.iter().enumerate() {
        match (b, start) {
            (b'<', _) => start = Some(i),
            (b'>', Some(st)) => {
                out.push((st, i + 1));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// Byte ranges of ` name="value"` attributes.
fn attributes(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        if s[i] == b'=' && s.get(i + 1) == Some(&b'"') {
            let mut st = i;
            while st > 0 && s[st - 1] != b' ' && s[st - 1] != b'<' {
                st -= 1;
            }
            let mut end = i + 2;
            while end < s.len() && s[end] != b'"' {
                end += 1;
            }
            out.push((st, (end + 1).min(s.len())));
            i = end;
        }
        i += 1;
    }
    out
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut s = text.as_bytes().to_vec();
    for m in mutations {
        if s.is_empty() {
            break;
        }
        match *m {
            Mutation::Truncate(i) => s.truncate(i % s.len()),
            Mutation::Replace(i, b) => {
                let k = i % s.len();
                s[k] = b;
            }
            Mutation::DeleteTag(i) => {
                let t = tags(&s);
                if !t.is_empty() {
                    let (a, b) = t[i % t.len()];
                    s.drain(a..b);
                }
            }
            Mutation::SwapTags(i, j) => {
                let t = tags(&s);
                if t.len() >= 2 {
                    let (x, y) = (t[i % t.len()], t[j % t.len()]);
                    let (first, second) = if x.0 <= y.0 { (x, y) } else { (y, x) };
                    if first != second {
                        let mut out = s[..first.0].to_vec();
                        out.extend_from_slice(&s[second.0..second.1]);
                        out.extend_from_slice(&s[first.1..second.0]);
                        out.extend_from_slice(&s[first.0..first.1]);
                        out.extend_from_slice(&s[second.1..]);
                        s = out;
                    }
                }
            }
            Mutation::DeleteAttribute(i) => {
                let t = attributes(&s);
                if !t.is_empty() {
                    let (a, b) = t[i % t.len()];
                    s.drain(a..b);
                }
            }
        }
    }
    String::from_utf8_lossy(&s).into_owned()
}

fn exercise(text: &str) {
    if let Ok(plant) = UrdfPlant::from_urdf_str(text, &ModelOptions::default()) {
        let n = plant.dof();
        let mut ws = plant.workspace();
        let q = DVector::from_element(n, 0.3);
        let mut m = nalgebra::DMatrix::zeros(n, n);
        let mut v = DVector::zeros(n);
        plant.mass_matrix(&mut ws, &q, &mut m);
        plant.mass_matrix_dot(&mut ws, &q, &q, &mut m);
        plant.inverse_dynamics(&mut ws, &q, &q, &q, &mut v);
        let _ = plant.forward_dynamics(&mut ws, &q, &q, &q, &mut v);
        let _ = plant.energy(&mut ws, &q, &q);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn mutated_two_link_never_panics(mutations in prop::collection::vec(mutation(), 1..4)) {
        exercise(&apply(TWO_LINK, &mutations));
    }

    #[test]
    fn mutated_random_tree_never_panics(joints in random_tree(), mutations in prop::collection::vec(mutation(), 1..4)) {
        exercise(&apply(&tree_urdf(&joints), &mutations));
    }
}
