//! The scenario loader on mutated scenario files: an error or a scenario,
//! never a panic or a hang. Each case mutates one of the shipped files a few
//! times (a line deleted, duplicated or swapped, a number replaced by an
//! awkward value, the text cut short) and loads the result. `cargo test`
//! runs a bounded number of cases; `FIELDTREE_FUZZ_CASES=20000` runs more.

use fieldtree::scenario::Scenario;
use fieldtree_integration::configs_dir;
use proptest::prelude::*;
use proptest::test_runner::Config;

const AWKWARD: [&str; 16] = [
    "nan",
    "inf",
    "-inf",
    "0",
    "-0.0",
    "-1",
    "1e308",
    "1e-308",
    "3.5",
    "18446744073709551616",
    "\"x\"",
    "[]",
    "{}",
    "[1.0, 2.0, 3.0]",
    "true",
    "-9223372036854775808",
];

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Number(usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        any::<usize>().prop_map(Mutation::Duplicate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (any::<usize>(), 0..AWKWARD.len()).prop_map(|(a, b)| Mutation::Number(a, b)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    for m in mutations {
        let n = lines.len().max(1);
        match *m {
            Mutation::Delete(i) if !lines.is_empty() => {
                lines.remove(i % n);
            }
            Mutation::Duplicate(i) if !lines.is_empty() => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
            Mutation::Number(i, v) if !lines.is_empty() => {
                // Replace the first number on the chosen line, if it has one.
                let line = &lines[i % n];
                if let Some(start) = line.find(|c: char| c.is_ascii_digit()) {
                    let end = line[start..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e'))
                        .map_or(line.len(), |e| start + e);
                    lines[i % n] = format!("{}{}{}", &line[..start], AWKWARD[v], &line[end..]);
                }
            }
            Mutation::Truncate(i) => {
                let joined = lines.join("\n");
                let mut cut = i % (joined.len() + 1);
                while !joined.is_char_boundary(cut) {
                    cut -= 1;
                }
                lines = joined[..cut].lines().map(str::to_owned).collect();
            }
            _ => {}
        }
    }
    lines.join("\n")
}

fn cases() -> u32 {
    std::env::var("FIELDTREE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(96)
}

fn check(name: &str, mutations: &[Mutation]) {
    let file = configs_dir().join(name);
    let text = std::fs::read_to_string(&file).unwrap();
    let mutated = apply(&text, mutations);
    // Loading either fails with a message naming the file, or succeeds.
    if let Err(e) = Scenario::from_toml(&mutated, &file) {
        let message = e.to_string();
        assert!(message.contains(name), "error without the file: {message}");
        assert!(!message.contains("NaN %"), "{message}");
    }
}

proptest! {
    #![proptest_config(Config { cases: cases(), ..Config::default() })]

    #[test]
    fn mutated_maps_load_or_fail_cleanly(mutations in prop::collection::vec(mutation(), 1..4)) {
        check("env_b.toml", &mutations);
        check("space_two_barriers.toml", &mutations);
    }

    #[test]
    fn mutated_arm_scenarios_load_or_fail_cleanly(mutations in prop::collection::vec(mutation(), 1..3)) {
        check("c5_two_barriers.toml", &mutations);
    }
}
