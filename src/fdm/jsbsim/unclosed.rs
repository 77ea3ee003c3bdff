//! Where a malformed XML file went wrong, for the error message: the elements still open at
//! a byte offset, found by a light scan of the tags (comments, CDATA, processing
//! instructions and declarations skipped). roxmltree reports a missing close tag where it
//! noticed it (often the end of the file); the open element is where a person looks.

/// The elements open just before byte `upto` of `text`, outermost first, each with the byte
/// offset of its `<`.
pub fn open_elements(text: &str, upto: usize) -> Vec<(String, usize)> {
    let b = text.as_bytes();
    let upto = upto.min(b.len());
    let mut stack: Vec<(String, usize)> = vec![];
    let mut i = 0;
    while let Some(k) = b[i..upto].iter().position(|&c| c == b'<') {
        let at = i + k;
        let rest = &text[at..upto];
        let skip_to = |end: &str| rest.find(end).map(|e| at + e + end.len());
        let next = if rest.starts_with("<!--") {
            skip_to("-->")
        } else if rest.starts_with("<![CDATA[") {
            skip_to("]]>")
        } else if rest.starts_with("<?") {
            skip_to("?>")
        } else if rest.starts_with("<!") {
            skip_to(">")
        } else {
            let Some(end) = tag_end(rest) else { break };
            let tag = &rest[1..end];
            let name: String = tag.trim_start_matches('/').chars().take_while(|c| !c.is_whitespace() && *c != '/' && *c != '>').collect();
            if let Some(closed) = tag.strip_prefix('/') {
                let closed = closed.trim();
                if let Some(p) = stack.iter().rposition(|(n, _)| n == closed) {
                    stack.truncate(p);
                }
            } else if !tag.ends_with('/') && !name.is_empty() {
                stack.push((name, at));
            }
            Some(at + end + 1)
        };
        match next {
            Some(n) => i = n,
            None => break,
        }
    }
    stack
}

/// The offset of the `>` that ends the tag starting `s` (quotes in attributes respected).
fn tag_end(s: &str) -> Option<usize> {
    let mut quote = None;
    for (k, c) in s.char_indices().skip(1) {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '>') => return Some(k),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_element_left_open() {
        let t = "<?xml version=\"1.0\"?>\n<a>\n <!-- <x> -->\n <b attr=\"1>2\">\n  <c/>\n  <d></d>\n</a>";
        let open = open_elements(t, t.find("</a>").unwrap());
        assert_eq!(open.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(), ["a", "b"]);
        assert_eq!(&t[open[1].1..open[1].1 + 2], "<b");
    }
}
