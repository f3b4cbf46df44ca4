//! Broken URDF text never panics: every mutation of the C5 file either
//! loads or returns a typed error.

use fieldtree_kinematics::{Chain, jaka_c5};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Replaces the `index`-th attribute value of the text with `replacement`.
fn replace_attribute_value(text: &str, index: usize, replacement: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    let mut seen = 0;
    while let Some(start) = rest.find("=\"") {
        let (head, tail) = rest.split_at(start + 2);
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        out.push_str(if seen == index {
            replacement
        } else {
            &tail[..end]
        });
        seen += 1;
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn mutated_c5_urdf_never_panics() {
    let original = jaka_c5::URDF;
    let attributes = original.matches("=\"").count();
    let replacements = [
        "NaN",
        "inf",
        "-inf",
        "-1",
        "0",
        "1e308",
        "abc",
        "",
        "1 2",
        "0 0 0 0",
        "package://x/y.stl",
        "link2",
        "base_link",
        "floating",
        "planar",
        "continuous",
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(51);
    let (mut loaded, mut rejected) = (0, 0);
    for _ in 0..600 {
        let mut text = original.to_string();
        for _ in 0..rng.random_range(1..=3) {
            let index = rng.random_range(0..attributes);
            let replacement = replacements[rng.random_range(0..replacements.len())];
            text = replace_attribute_value(&text, index, replacement);
        }
        if rng.random_range(0..4) == 0 {
            // Also cut the text somewhere.
            let cut = rng.random_range(0..text.len());
            let cut = (0..=cut)
                .rev()
                .find(|&i| text.is_char_boundary(i))
                .unwrap_or(0);
            text.truncate(cut);
        }
        let outcome = std::panic::catch_unwind(|| {
            Chain::from_urdf_str(&text, Some("base_link"), Some("link6"), None)
        });
        match outcome {
            Ok(Ok(_)) => loaded += 1,
            Ok(Err(error)) => {
                assert!(!error.to_string().is_empty());
                rejected += 1;
            }
            Err(_) => panic!("loading panicked on:\n{text}"),
        }
    }
    println!("mutated URDFs: {loaded} loaded, {rejected} rejected with a typed error, 0 panics");
    assert!(rejected > 0 && loaded + rejected == 600);
}
