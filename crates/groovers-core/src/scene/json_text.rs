//! Lets non-finite number tokens through JSON parsing so validation can name their field.
//!
//! JSON has no NaN or infinity, but Python's `json.dumps` writes `NaN`, `Infinity` and
//! `-Infinity` for them. serde_json would stop at such a token with a bare syntax error; we
//! rewrite each one (outside strings) into a marker string instead, which the validator then
//! reports as "expected a finite number, got NaN" at the right field path.

/// Prefix of the marker string that stands for a non-finite number token.
pub(crate) const NON_FINITE_MARKER: &str = "\u{1}groovers-non-finite:";

/// The marker as written inside a JSON string literal (a raw control character is not allowed).
const ESCAPED_MARKER: &str = "\\u0001groovers-non-finite:";

const TOKENS: [&str; 3] = ["-Infinity", "Infinity", "NaN"];

/// Returns `text` with every bare `NaN`, `Infinity` or `-Infinity` token replaced by a quoted
/// marker string; everything else, string contents included, is copied unchanged.
pub(crate) fn quote_non_finite_tokens(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
        } else if let Some(token) = TOKENS.iter().find(|t| rest.starts_with(**t)) {
            out.push('"');
            out.push_str(ESCAPED_MARKER);
            out.push_str(token);
            out.push('"');
            rest = &rest[token.len()..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rewrites_bare_tokens_only() {
        let text = r#"{"a": NaN, "b": [-Infinity, Infinity], "c": "NaN \" Infinity"}"#;
        let out = quote_non_finite_tokens(text);
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["a"], format!("{NON_FINITE_MARKER}NaN"));
        assert_eq!(v["b"][0], format!("{NON_FINITE_MARKER}-Infinity"));
        assert_eq!(v["b"][1], format!("{NON_FINITE_MARKER}Infinity"));
        assert_eq!(v["c"], "NaN \" Infinity");
    }
}
