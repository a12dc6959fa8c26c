//! A cheap pre-scan of URDF text, run before urdf-rs parses it.
//!
//! urdf-rs builds a DOM and recurses once per nesting level, so 30,000 nested unknown
//! elements overflow the stack (an abort, not an error), and its size is unbounded. One linear
//! pass over the bytes, with no recursion and memory bounded by the depth limit, first checks:
//! - the text length against [`ModelOptions::max_urdf_bytes`](super::ModelOptions);
//! - the element nesting depth against [`ModelOptions::max_urdf_depth`](super::ModelOptions);
//! - that there is exactly one root element (a second `<robot>` would be ignored silently);
//! - that every `revolute` and `prismatic` `<joint>` has a `<limit>` with `effort` and
//!   `velocity` (urdfdom rejects the file otherwise; urdf-rs would give zeros).
//!
//! It also removes `<texture>` elements without a `filename` (urdfdom accepts them, urdf-rs
//! fails the whole file; textures are never used here).
//!
//! Comments, CDATA sections, processing instructions and the DOCTYPE are skipped. The scan
//! is not a validator: text it cannot make sense of is passed on for urdf-rs to reject.

use std::borrow::Cow;

use super::error::RobotError;

/// What the scan learnt, and the text to hand to urdf-rs.
pub(crate) struct Prescan<'a> {
    /// The text with filename-less `<texture>` elements removed.
    pub(crate) text: Cow<'a, str>,
}

/// Finds `needle` in `haystack` from `from`; returns the index of its first byte.
fn find(haystack: &[u8], from: usize, needle: &[u8]) -> Option<usize> {
    haystack
        .get(from..)?
        .windows(needle.len())
        .position(|w| w == needle)
        .map(|p| p + from)
}

/// Index just past the `>` that closes the tag starting at `start`, skipping quoted values.
fn tag_end(b: &[u8], start: usize) -> Option<usize> {
    let mut quote = None;
    for (i, &c) in b.iter().enumerate().skip(start) {
        match (quote, c) {
            (None, b'"' | b'\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, b'>') => return Some(i + 1),
            _ => {}
        }
    }
    None
}

/// Index just past a `<!DOCTYPE ...>` (with an optional `[...]` internal subset).
fn doctype_end(b: &[u8], start: usize) -> Option<usize> {
    let mut brackets = 0usize;
    let mut quote = None;
    for (i, &c) in b.iter().enumerate().skip(start) {
        match (quote, c) {
            (None, b'"' | b'\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, b'[') => brackets += 1,
            (None, b']') => brackets = brackets.saturating_sub(1),
            (None, b'>') if brackets == 0 => return Some(i + 1),
            _ => {}
        }
    }
    None
}

fn is_space(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\r' | b'\n')
}

/// Decodes the predefined XML entities and numeric character references.
fn unescape(raw: &str) -> Cow<'_, str> {
    if !raw.contains('&') {
        return Cow::Borrowed(raw);
    }
    let mut out = String::with_capacity(raw.len());
    let mut rest = raw;
    while let Some(amp) = rest.find('&') {
        out.push_str(rest.get(..amp).unwrap_or_default());
        let tail = rest.get(amp..).unwrap_or_default();
        let Some(semi) = tail.find(';') else {
            out.push_str(tail);
            return Cow::Owned(out);
        };
        let entity = tail.get(1..semi).unwrap_or_default();
        let decoded = match entity {
            "lt" => Some('<'),
            "gt" => Some('>'),
            "amp" => Some('&'),
            "quot" => Some('"'),
            "apos" => Some('\''),
            _ => entity
                .strip_prefix("#x")
                .map(|h| u32::from_str_radix(h, 16))
                .or_else(|| entity.strip_prefix('#').map(str::parse::<u32>))
                .and_then(Result::ok)
                .and_then(char::from_u32),
        };
        match decoded {
            Some(c) => out.push(c),
            None => out.push_str(tail.get(..=semi).unwrap_or_default()),
        }
        rest = tail.get(semi + 1..).unwrap_or_default();
    }
    out.push_str(rest);
    Cow::Owned(out)
}

/// A start tag: its name, attributes and whether it closes itself.
struct StartTag<'a> {
    name: &'a str,
    attributes: Vec<(&'a str, &'a str)>,
    self_closing: bool,
}

/// Parses the start tag `text` (from `<` to `>` inclusive).
fn start_tag(text: &str) -> StartTag<'_> {
    let inner = text
        .strip_prefix('<')
        .and_then(|t| t.strip_suffix('>'))
        .unwrap_or_default();
    let (inner, self_closing) = match inner.strip_suffix('/') {
        Some(i) => (i, true),
        None => (inner, false),
    };
    let name_end = inner
        .bytes()
        .position(|c| is_space(c) || c == b'/')
        .unwrap_or(inner.len());
    let (name, mut rest) = inner.split_at(name_end);
    let mut attributes = Vec::new();
    loop {
        rest = rest.trim_start();
        let Some(eq) = rest.find('=') else { break };
        let key = rest.get(..eq).unwrap_or_default().trim();
        let after = rest.get(eq + 1..).unwrap_or_default().trim_start();
        let Some(quote) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let body = after.get(1..).unwrap_or_default();
        let Some(close) = body.find(quote) else { break };
        attributes.push((key, body.get(..close).unwrap_or_default()));
        rest = body.get(close + 1..).unwrap_or_default();
    }
    StartTag {
        name,
        attributes,
        self_closing,
    }
}

impl StartTag<'_> {
    fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| *v)
    }
}

/// A top-level `<joint>` being scanned.
struct OpenJoint {
    name: String,
    kind: Option<&'static str>,
    limit: Option<(bool, bool)>,
}

impl OpenJoint {
    /// The urdfdom rule: revolute and prismatic joints need `<limit effort velocity>`.
    fn check(&self) -> Result<(), RobotError> {
        let Some(kind) = self.kind else {
            return Ok(());
        };
        let missing = match self.limit {
            None => "<limit>",
            Some((false, _)) => "<limit effort>",
            Some((true, false)) => "<limit velocity>",
            Some((true, true)) => return Ok(()),
        };
        Err(RobotError::MissingLimit {
            joint: self.name.clone(),
            kind,
            missing,
        })
    }
}

/// At most this many bytes of an element name go into an error message.
const NAME_IN_MESSAGE: usize = 64;

fn short(name: &str) -> String {
    name.chars().take(NAME_IN_MESSAGE).collect()
}

/// Scans `xml` (see the module docs).
///
/// # Errors
/// [`RobotError::TooLarge`], [`RobotError::TooDeep`], [`RobotError::MultipleRootElements`]
/// and [`RobotError::MissingLimit`].
#[allow(
    clippy::too_many_lines,
    reason = "one linear tokenizer loop; splitting it would thread its state through helpers"
)]
pub(crate) fn prescan(
    xml: &str,
    max_bytes: usize,
    max_depth: usize,
) -> Result<Prescan<'_>, RobotError> {
    if xml.len() > max_bytes {
        return Err(RobotError::TooLarge {
            bytes: xml.len(),
            limit: max_bytes,
        });
    }
    let b = xml.as_bytes();
    // Names of the open elements.
    let mut stack: Vec<&str> = Vec::new();
    let mut first_root: Option<&str> = None;
    let mut joint: Option<OpenJoint> = None;
    let mut removals: Vec<(usize, usize)> = Vec::new();
    // Depth of an open `<texture>` that is to be removed, and where it started.
    let mut removing: Option<(usize, usize)> = None;
    let mut i = 0;
    while let Some(start) = find(b, i, b"<") {
        let rest = b.get(start..).unwrap_or_default();
        if rest.starts_with(b"<!--") {
            let Some(e) = find(b, start + 4, b"-->") else {
                break;
            };
            i = e + 3;
        } else if rest.starts_with(b"<![CDATA[") {
            let Some(e) = find(b, start + 9, b"]]>") else {
                break;
            };
            i = e + 3;
        } else if rest.starts_with(b"<?") {
            let Some(e) = find(b, start + 2, b"?>") else {
                break;
            };
            i = e + 2;
        } else if rest.starts_with(b"<!") {
            let Some(e) = doctype_end(b, start + 2) else {
                break;
            };
            i = e;
        } else if rest.starts_with(b"</") {
            let Some(e) = tag_end(b, start) else { break };
            i = e;
            let closed = stack.pop();
            if let (Some((from, depth)), Some(_)) = (removing, closed)
                && stack.len() + 1 == depth
            {
                removals.push((from, e));
                removing = None;
            }
            if stack.len() == 1
                && let Some(j) = joint.take()
            {
                j.check()?;
            }
        } else {
            let Some(e) = tag_end(b, start) else { break };
            i = e;
            let tag = start_tag(xml.get(start..e).unwrap_or_default());
            let depth = stack.len() + 1;
            if depth > max_depth {
                return Err(RobotError::TooDeep {
                    element: short(tag.name),
                    depth,
                    limit: max_depth,
                });
            }
            if depth == 1 {
                if let Some(first) = first_root {
                    return Err(RobotError::MultipleRootElements {
                        first: short(first),
                        element: short(tag.name),
                    });
                }
                first_root = Some(tag.name);
            }
            let parent = stack.last().copied();
            match (depth, tag.name, parent) {
                (2, "joint", _) => {
                    let kind = match tag.attribute("type") {
                        Some("revolute") => Some("revolute"),
                        Some("prismatic") => Some("prismatic"),
                        _ => None,
                    };
                    let open = OpenJoint {
                        name: unescape(tag.attribute("name").unwrap_or_default()).into_owned(),
                        kind,
                        limit: None,
                    };
                    if tag.self_closing {
                        open.check()?;
                    } else {
                        joint = Some(open);
                    }
                }
                (3, "limit", Some("joint")) => {
                    if let Some(j) = joint.as_mut()
                        && j.limit.is_none()
                    {
                        j.limit = Some((
                            tag.attribute("effort").is_some(),
                            tag.attribute("velocity").is_some(),
                        ));
                    }
                }
                (_, "texture", Some("material"))
                    if removing.is_none() && tag.attribute("filename").is_none() =>
                {
                    if tag.self_closing {
                        removals.push((start, e));
                    } else {
                        removing = Some((start, depth));
                    }
                }
                _ => {}
            }
            if !tag.self_closing {
                stack.push(tag.name);
            }
        }
    }
    let text = if removals.is_empty() {
        Cow::Borrowed(xml)
    } else {
        let mut out = String::with_capacity(xml.len());
        let mut at = 0;
        for (from, to) in removals {
            out.push_str(xml.get(at..from).unwrap_or_default());
            at = to;
        }
        out.push_str(xml.get(at..).unwrap_or_default());
        Cow::Owned(out)
    };
    Ok(Prescan { text })
}
