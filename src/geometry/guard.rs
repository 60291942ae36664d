//! Size checks run on a mesh file's bytes before mesh-loader sees them.
//!
//! mesh-loader trusts the counts a file declares: a COLLADA `<float_array count="4000000000">`
//! or `<triangles count=...>` makes it reserve that many elements up front, and failing to
//! allocate gigabytes aborts the process (no error, no panic to catch). Every count a file
//! declares stands for at least one byte of that file, so these checks bound each of them by the
//! file's length. Binary STL is checked against its own header: it must be exactly
//! `84 + 50·n` bytes for the `n` triangles it announces. One COLLADA construct is refused
//! outright: a `<Name_array>` or `<IDREF_array>` with content, on which mesh-loader 0.1 loops
//! forever.

use std::collections::HashMap;

/// The bytes of a binary STL before the first triangle: an 80-byte header and a `u32` count.
const STL_HEADER_BYTES: u64 = 84;
/// The bytes of one binary STL triangle: normal, three corners (12 × f32) and a `u16`.
const STL_TRIANGLE_BYTES: u64 = 50;

/// The deepest element nesting graspmc reads in XML (URDF, COLLADA); real files stay below
/// twenty. The XML parsers recurse per level, so a deeper file would overflow the stack.
pub const MAX_XML_DEPTH: usize = 256;

/// Refuses XML whose elements nest deeper than [`MAX_XML_DEPTH`], before any parser sees it.
///
/// Counts start tags against end tags, skipping comments, CDATA, declarations and
/// self-closing tags; malformed XML is left for the parser to report.
pub(crate) fn check_xml_nesting(bytes: &[u8]) -> Result<(), String> {
    let find = |haystack: &[u8], needle: &[u8]| haystack.windows(needle.len()).position(|w| w == needle);
    let mut depth = 0usize;
    let mut rest = bytes;
    while let Some(start) = rest.iter().position(|&b| b == b'<') {
        rest = &rest[start..];
        let skip_to = |end: &[u8]| find(rest, end).map_or(rest.len(), |at| at + end.len());
        let consumed = if rest.starts_with(b"<!--") {
            skip_to(b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            skip_to(b"]]>")
        } else {
            let tag_end = skip_to(b">");
            let tag = &rest[..tag_end];
            if tag.starts_with(b"</") {
                depth = depth.saturating_sub(1);
            } else if !(tag.starts_with(b"<?") || tag.starts_with(b"<!") || tag.ends_with(b"/>")) {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(format!("elements are nested more than {MAX_XML_DEPTH} deep"));
                }
            }
            tag_end
        };
        rest = &rest[consumed..];
    }
    Ok(())
}

/// Checks an STL file: text starting with `solid` passes (the parser's allocations follow the
/// text), anything else is binary and must be as long as its header says.
///
/// A binary header may start with `solid` too; such a file still counts as binary when it holds
/// a NUL byte, as binary triangles almost always do and text never does. Up to two trailing
/// newline bytes after the triangles are tolerated, as by mesh-loader.
pub(super) fn check_stl(bytes: &[u8]) -> Result<(), String> {
    let is_text = !bytes.contains(&0);
    if is_text && bytes.trim_ascii_start().starts_with(b"solid") {
        return Ok(());
    }
    binary_stl_mismatch(bytes).map_or(Ok(()), Err)
}

/// Why `bytes` is not a well-sized binary STL, or `None` if it is one.
fn binary_stl_mismatch(bytes: &[u8]) -> Option<String> {
    let length = bytes.len() as u64;
    let Some(count) = bytes.get(80..84) else {
        return Some(format!(
            "{length} bytes is too short for a binary STL ({STL_HEADER_BYTES} bytes of header and count)"
        ));
    };
    let announced = u64::from(u32::from_le_bytes([count[0], count[1], count[2], count[3]]));
    let expected = STL_HEADER_BYTES + STL_TRIANGLE_BYTES * announced;
    let trailer = bytes.get(expected as usize..).unwrap_or_default();
    if length >= expected && matches!(trailer, b"" | b"\n" | b"\r\n") {
        return None;
    }
    Some(format!(
        "binary STL header announces {announced} triangles ({expected} bytes), but the file has {length} bytes"
    ))
}

/// Checks a COLLADA file's declared counts against its length (see the module doc).
///
/// Every `count`, `stride`, `offset` and `set` attribute must be a plain decimal number no larger
/// than the file's length; each primitive's index count (`count` triangles × 3 × the number of
/// interleaved inputs, or the sum of `<vcount>` for a polylist) likewise; and an accessor may not
/// read more values than its `<float_array>` declares. XML entity declarations are refused,
/// since they could spell any of these numbers indirectly, and so are string arrays with content
/// (see the module doc). Element names are compared without their namespace prefix, as
/// mesh-loader does.
pub(super) fn check_collada(bytes: &[u8]) -> Result<(), String> {
    check_xml_nesting(bytes)?;
    if bytes.windows(8).any(|w| w == b"<!ENTITY") {
        return Err("XML entity declarations (<!ENTITY>) are not accepted in COLLADA files".into());
    }
    let limit = bytes.len() as u64;
    let mut arrays: HashMap<&[u8], u64> = HashMap::new();
    let mut accessors: Vec<(&[u8], u64, u64)> = Vec::new();
    let mut primitive: Option<PrimitiveCounts> = None;
    let mut scanner = TagScanner { bytes, position: 0 };
    while let Some(tag) = scanner.next_tag()? {
        let Tag::Start { name, attributes } = tag else {
            if let Tag::End { name } = tag
                && primitive.as_ref().is_some_and(|p| p.element == name)
                && let Some(finished) = primitive.take()
            {
                finished.check(limit)?;
            }
            continue;
        };
        let mut numbers: HashMap<&[u8], u64> = HashMap::new();
        for (attribute, value) in &attributes {
            if matches!(*attribute, b"count" | b"stride" | b"offset" | b"set") {
                let number = plain_number(value)
                    .filter(|n| *n <= limit)
                    .ok_or_else(|| {
                        format!(
                            "<{}> attribute {}=\"{}\" is not a decimal number of at most the file's length ({limit})",
                            String::from_utf8_lossy(name),
                            String::from_utf8_lossy(attribute),
                            String::from_utf8_lossy(value)
                        )
                    })?;
                numbers.insert(attribute, number);
            }
        }
        let attribute = |wanted: &[u8]| attributes.iter().find(|(a, _)| *a == wanted).map(|(_, v)| *v);
        match name {
            b"float_array" => {
                if let Some(id) = attribute(b"id") {
                    arrays.insert(id, numbers.get(&b"count"[..]).copied().unwrap_or(0));
                }
            }
            b"accessor" => {
                let source = attribute(b"source").unwrap_or_default();
                let count = numbers.get(&b"count"[..]).copied().unwrap_or(0);
                let stride = numbers.get(&b"stride"[..]).copied().unwrap_or(1);
                accessors.push((source.strip_prefix(b"#").unwrap_or(source), count, stride));
            }
            b"triangles" | b"polylist" | b"lines" | b"polygons" | b"linestrips" | b"trifans"
            | b"tristrips" => {
                primitive = Some(PrimitiveCounts {
                    element: name,
                    count: numbers.get(&b"count"[..]).copied().unwrap_or(0),
                    inputs: 0,
                    vcount_sum: 0,
                });
            }
            b"input" => {
                if let (Some(open), Some(offset)) = (primitive.as_mut(), numbers.get(&b"offset"[..])) {
                    open.inputs = open.inputs.max(offset + 1);
                }
            }
            b"vcount" => {
                if let Some(open) = primitive.as_mut() {
                    open.vcount_sum = open.vcount_sum.saturating_add(sum_of_numbers(scanner.text())?);
                }
            }
            b"Name_array" | b"IDREF_array" if !scanner.text().trim_ascii().is_empty() => {
                return Err(format!(
                    "<{}> with content is not supported (mesh-loader 0.1 never finishes reading it)",
                    String::from_utf8_lossy(name)
                ));
            }
            _ => {}
        }
    }
    for (source, count, stride) in accessors {
        if let Some(&available) = arrays.get(source)
            && count.saturating_mul(stride) > available
        {
            return Err(format!(
                "<accessor source=\"#{}\"> reads {count} × {stride} values from an array of {available}",
                String::from_utf8_lossy(source)
            ));
        }
    }
    Ok(())
}

/// The counts of one open COLLADA primitive element (`<triangles>`, `<polylist>`, ...).
struct PrimitiveCounts<'a> {
    element: &'a [u8],
    count: u64,
    /// The number of interleaved inputs: the largest `<input offset>` + 1.
    inputs: u64,
    vcount_sum: u64,
}

impl PrimitiveCounts<'_> {
    /// The number of indices mesh-loader reserves for this primitive must fit in the file.
    fn check(&self, limit: u64) -> Result<(), String> {
        let corners = match self.element {
            b"triangles" => self.count.saturating_mul(3),
            b"lines" => self.count.saturating_mul(2),
            b"polylist" => self.vcount_sum,
            _ => 0, // read <p> by <p>, without reserving ahead
        };
        let indices = corners.saturating_mul(self.inputs);
        if indices > limit {
            return Err(format!(
                "<{}> declares {indices} indices, more than the file's length ({limit} bytes) can hold",
                String::from_utf8_lossy(self.element)
            ));
        }
        Ok(())
    }
}

/// The sum of the whitespace-separated decimal numbers of a `<vcount>` text; anything else in
/// it is an error.
fn sum_of_numbers(text: &[u8]) -> Result<u64, String> {
    text.split(u8::is_ascii_whitespace)
        .filter(|word| !word.is_empty())
        .try_fold(0u64, |sum, word| {
            plain_number(word).map(|n| sum.saturating_add(n)).ok_or_else(|| {
                format!(
                    "<vcount> holds `{}`, not a decimal number",
                    String::from_utf8_lossy(word)
                )
            })
        })
}

/// A run of ASCII digits as a number (saturating), or `None` if `value` is anything else.
fn plain_number(value: &[u8]) -> Option<u64> {
    if value.is_empty() || !value.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(value.iter().fold(0u64, |n, digit| {
        n.saturating_mul(10).saturating_add(u64::from(digit - b'0'))
    }))
}

/// One XML tag: its name and, for a start tag, its attributes (raw, undecoded values).
enum Tag<'a> {
    Start {
        name: &'a [u8],
        attributes: Vec<(&'a [u8], &'a [u8])>,
    },
    End {
        name: &'a [u8],
    },
}

/// A forward scan over the tags of an XML document, skipping comments, CDATA, processing
/// instructions and the DOCTYPE. Only as much XML as the checks need; malformed markup is an
/// error (mesh-loader's XML parser would refuse it too).
struct TagScanner<'a> {
    bytes: &'a [u8],
    position: usize,
}

impl<'a> TagScanner<'a> {
    fn next_tag(&mut self) -> Result<Option<Tag<'a>>, String> {
        loop {
            let Some(offset) = self.rest().iter().position(|&b| b == b'<') else {
                return Ok(None);
            };
            self.position += offset;
            let rest = self.rest();
            let skip_to = |terminator: &[u8]| {
                find(rest, terminator)
                    .map(|end| end + terminator.len())
                    .ok_or_else(|| format!("unterminated markup at byte {}", self.position))
            };
            if rest.starts_with(b"<!--") {
                self.position += skip_to(b"-->")?;
            } else if rest.starts_with(b"<![CDATA[") {
                self.position += skip_to(b"]]>")?;
            } else if rest.starts_with(b"<?") {
                self.position += skip_to(b"?>")?;
            } else if rest.starts_with(b"<!") {
                // A DOCTYPE with an internal subset `[...]` ends at `]>`, other declarations at `>`.
                let bracket = rest.iter().position(|&b| b == b'[');
                let close = rest.iter().position(|&b| b == b'>');
                let has_internal_subset = matches!((bracket, close), (Some(b), Some(c)) if b < c);
                self.position += skip_to(if has_internal_subset { b"]>" } else { b">" })?;
            } else if let Some(after) = rest.strip_prefix(b"</") {
                let end = after
                    .iter()
                    .position(|&b| b == b'>')
                    .ok_or("unterminated end tag")?;
                self.position += 2 + end + 1;
                return Ok(Some(Tag::End {
                    name: local_name(after[..end].trim_ascii()),
                }));
            } else {
                return self.start_tag().map(Some);
            }
        }
    }

    /// Parses `<name attr="value" ...>` or `.../>` at the current position.
    fn start_tag(&mut self) -> Result<Tag<'a>, String> {
        self.position += 1;
        let name = local_name(self.take_while(|b| !b.is_ascii_whitespace() && b != b'>' && b != b'/'));
        let mut attributes = Vec::new();
        loop {
            self.take_while(|b| b.is_ascii_whitespace());
            match self.rest().first() {
                None => return Err("unterminated start tag".into()),
                Some(b'>') => {
                    self.position += 1;
                    break;
                }
                Some(b'/') if self.rest().starts_with(b"/>") => {
                    self.position += 2;
                    break;
                }
                Some(_) => {}
            }
            let attribute = self.take_while(|b| !b.is_ascii_whitespace() && b != b'=' && b != b'>');
            self.take_while(|b| b.is_ascii_whitespace());
            if self.rest().first() != Some(&b'=') {
                return Err(format!(
                    "attribute `{}` without a value at byte {}",
                    String::from_utf8_lossy(attribute),
                    self.position
                ));
            }
            self.position += 1;
            self.take_while(|b| b.is_ascii_whitespace());
            let quote = *self
                .rest()
                .first()
                .filter(|q| **q == b'"' || **q == b'\'')
                .ok_or_else(|| format!("unquoted attribute value at byte {}", self.position))?;
            self.position += 1;
            let value = self.take_while(|b| b != quote);
            if self.rest().is_empty() {
                return Err("unterminated attribute value".into());
            }
            self.position += 1;
            attributes.push((attribute, value));
        }
        Ok(Tag::Start { name, attributes })
    }

    /// The text that follows, up to the next tag.
    fn text(&mut self) -> &'a [u8] {
        self.take_while(|b| b != b'<')
    }

    fn rest(&self) -> &'a [u8] {
        &self.bytes[self.position..]
    }

    fn take_while(&mut self, keep: impl Fn(u8) -> bool) -> &'a [u8] {
        let rest = self.rest();
        let length = rest.iter().position(|&b| !keep(b)).unwrap_or(rest.len());
        self.position += length;
        &rest[..length]
    }
}

/// An element name without its namespace prefix (`c:triangles` → `triangles`).
fn local_name(name: &[u8]) -> &[u8] {
    name.rsplit(|&b| b == b':').next().unwrap_or(name)
}

/// The first position of `needle` in `haystack`.
fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary_stl(announced: u32, triangles: usize) -> Vec<u8> {
        let mut bytes = vec![0u8; 80];
        bytes.extend_from_slice(&announced.to_le_bytes());
        bytes.resize(84 + 50 * triangles, 0);
        bytes
    }

    #[test]
    fn binary_stl_must_match_its_header() {
        assert!(check_stl(&binary_stl(2, 2)).is_ok());
        let mut with_newline = binary_stl(2, 2);
        with_newline.push(b'\n');
        assert!(check_stl(&with_newline).is_ok());
        let error = check_stl(&binary_stl(1_000_000_000, 1)).unwrap_err();
        assert!(error.contains("1000000000 triangles"), "{error}");
        assert!(check_stl(&binary_stl(3, 2)).is_err());
        assert!(check_stl(&binary_stl(1, 2)).is_err());
        assert!(check_stl(b"tiny").unwrap_err().contains("too short"));
    }

    #[test]
    fn a_binary_stl_whose_header_says_solid_is_still_checked_as_binary() {
        let mut bytes = binary_stl(1, 1);
        bytes[..5].copy_from_slice(b"solid");
        assert!(check_stl(&bytes).is_ok());
        bytes.truncate(100);
        assert!(check_stl(&bytes).unwrap_err().contains("1 triangles"));
        // An ASCII file is left to the parser.
        assert!(check_stl(b"  solid cube\nendsolid cube\n").is_ok());
    }

    #[test]
    fn collada_counts_are_bounded_by_the_file_length() {
        let array = br#"<COLLADA><float_array id="a" count="4000000000">1 2 3</float_array></COLLADA>"#;
        assert!(check_collada(array).unwrap_err().contains("count=\"4000000000\""));
        let offset = br#"<COLLADA><triangles count="1"><input semantic="VERTEX" offset="4294967295"/></triangles></COLLADA>"#;
        assert!(check_collada(offset).is_err());
        let entity = br#"<!DOCTYPE x [<!ENTITY n "9999999999">]><COLLADA/>"#;
        assert!(check_collada(entity).unwrap_err().contains("ENTITY"));
        let encoded = br#"<COLLADA><float_array id="a" count="&#52;0">1</float_array></COLLADA>"#;
        assert!(check_collada(encoded).is_err());
    }

    #[test]
    fn collada_primitive_index_counts_are_bounded() {
        // 60 triangles × 3 corners × 2 inputs = 360 indices: more than this file's bytes.
        let triangles = br#"<COLLADA><!-- a > comment --><triangles count="60"><input semantic="VERTEX" offset="0"/><input semantic="NORMAL" offset='1'/><p>0 0 0 0 0 0</p></triangles></COLLADA>"#;
        assert!(check_collada(triangles).unwrap_err().contains("360 indices"));
        let polylist = br#"<COLLADA><polylist count="1"><input offset="0"/><vcount>3000000000</vcount></polylist></COLLADA>"#;
        assert!(check_collada(polylist).is_err());
        let small = br#"<COLLADA><polylist count="1"><input offset="0"/><vcount> 3 </vcount><p>0 1 2</p></polylist></COLLADA>"#;
        assert!(check_collada(small).is_ok());
    }

    #[test]
    fn prefixed_names_are_checked_and_string_arrays_with_content_refused() {
        let prefixed =
            br#"<c:COLLADA><c:triangles count="50"><c:input offset="0"/><c:input offset="1"/></c:triangles></c:COLLADA>"#;
        assert!(
            check_collada(prefixed)
                .unwrap_err()
                .contains("<triangles> declares 300 indices")
        );
        let names =
            br#"<COLLADA><source id="s"><Name_array id="n" count="1">joint</Name_array></source></COLLADA>"#;
        assert!(
            check_collada(names)
                .unwrap_err()
                .contains("<Name_array> with content")
        );
        let empty =
            br#"<COLLADA><source id="s"><IDREF_array id="n" count="0"> </IDREF_array></source></COLLADA>"#;
        assert!(check_collada(empty).is_ok());
    }

    #[test]
    fn collada_accessors_cannot_read_past_their_array() {
        let document = br##"<COLLADA><float_array id="p" count="3">0 0 0</float_array><accessor source="#p" count="2" stride="3"/></COLLADA>"##;
        assert!(
            check_collada(document)
                .unwrap_err()
                .contains("2 × 3 values from an array of 3")
        );
    }
}
