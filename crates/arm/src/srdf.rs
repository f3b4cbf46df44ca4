//! The `<disable_collisions link1=".." link2=".." reason=".."/>` elements of
//! a MoveIt-style SRDF, read by a small scanner (the format's other elements
//! are ignored), with the line of every entry kept for error messages.

use crate::error::ArmError;

/// One allowed (never checked) self-contact pair, as written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DisabledPair {
    /// `link1` attribute.
    pub link1: String,
    /// `link2` attribute.
    pub link2: String,
    /// `reason` attribute (empty without one).
    pub reason: String,
    /// 1-based line of the element.
    pub line: usize,
}

fn attribute(element: &str, name: &str) -> Option<String> {
    let mut rest = element;
    while let Some(at) = rest.find(name) {
        let before_ok = at == 0 || rest.as_bytes()[at - 1].is_ascii_whitespace();
        let after = rest[at + name.len()..].trim_start();
        if before_ok && let Some(after_eq) = after.strip_prefix('=') {
            let after_eq = after_eq.trim_start();
            let quote = after_eq.chars().next()?;
            if quote == '"' || quote == '\'' {
                let value = &after_eq[1..];
                let end = value.find(quote)?;
                return Some(value[..end].to_string());
            }
            return None;
        }
        rest = &rest[at + name.len()..];
    }
    None
}

/// Every `<disable_collisions>` element of `text`.
///
/// # Errors
/// [`ArmError::Srdf`] with the line for an element that is not closed or
/// lacks `link1` or `link2`.
///
/// # Example
/// ```
/// let pairs = fieldtree_arm::srdf::disabled_pairs(
///     r#"<robot name="r"><disable_collisions link1="a" link2="b" reason="Adjacent"/></robot>"#,
///     "<string>",
/// )?;
/// assert_eq!((pairs[0].link1.as_str(), pairs[0].link2.as_str()), ("a", "b"));
/// # Ok::<(), fieldtree_arm::ArmError>(())
/// ```
pub fn disabled_pairs(text: &str, file: &str) -> Result<Vec<DisabledPair>, ArmError> {
    let mut pairs = Vec::new();
    let mut rest = text;
    let mut offset = 0;
    // Comments may mention the element name; skip them.
    while let Some(at) = rest.find('<') {
        let tail = &rest[at..];
        let line = 1 + text[..offset + at].matches('\n').count();
        let error = |message: String| ArmError::Srdf {
            file: file.to_string(),
            line,
            message,
        };
        if tail.starts_with("<!--") {
            let end = tail
                .find("-->")
                .ok_or_else(|| error("comment is not closed".into()))?;
            offset += at + end + 3;
            rest = &text[offset..];
            continue;
        }
        let end = tail
            .find('>')
            .ok_or_else(|| error("element is not closed".into()))?;
        let element = &tail[..=end];
        if let Some(body) = element.strip_prefix("<disable_collisions")
            && body.starts_with(|c: char| c.is_ascii_whitespace() || c == '/' || c == '>')
        {
            let get = |name: &'static str| {
                attribute(body, name)
                    .ok_or_else(|| error(format!("disable_collisions without a {name} attribute")))
            };
            pairs.push(DisabledPair {
                link1: get("link1")?,
                link2: get("link2")?,
                reason: attribute(body, "reason").unwrap_or_default(),
                line,
            });
        }
        offset += at + end + 1;
        rest = &text[offset..];
    }
    Ok(pairs)
}
