//! The small part of CSV (RFC 4180, one record a line) that graspmc writes and reads: fields
//! separated by commas, a field quoted with `"` when it holds a comma or a quote (a quote
//! inside doubled), no line breaks inside fields.

/// A CSV document being built: a header, then rows of as many fields.
pub struct Csv {
    columns: usize,
    text: String,
}

impl Csv {
    /// A document with these column names.
    pub fn new<S: AsRef<str>>(header: &[S]) -> Self {
        let mut csv = Csv {
            columns: header.len(),
            text: String::new(),
        };
        csv.push_line(header.iter().map(|name| name.as_ref().to_owned()));
        csv
    }

    /// Appends a row.
    ///
    /// # Panics
    /// When the row does not have one field per column (a bug of the caller).
    pub fn row(&mut self, fields: impl IntoIterator<Item = String>) {
        let fields: Vec<String> = fields.into_iter().collect();
        assert_eq!(fields.len(), self.columns, "a CSV row must fill every column");
        self.push_line(fields);
    }

    fn push_line(&mut self, fields: impl IntoIterator<Item = String>) {
        let quoted: Vec<String> = fields.into_iter().map(|field| quote(&field)).collect();
        self.text.push_str(&quoted.join(","));
        self.text.push('\n');
    }

    /// The document's text.
    pub fn into_string(self) -> String {
        self.text
    }
}

/// `field` as a CSV field: quoted when needed.
fn quote(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_owned()
    }
}

/// The fields of one CSV line, unquoted; `Err` names what is malformed.
pub fn split_line(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    let mut at_field_start = true;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (false, '"') if at_field_start => quoted = true,
            (false, '"') => return Err("a quote inside an unquoted field".to_owned()),
            (false, ',') => {
                fields.push(std::mem::take(&mut field));
                at_field_start = true;
                continue;
            }
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => {
                quoted = false;
                if !matches!(chars.peek(), None | Some(',')) {
                    return Err("text after a closing quote".to_owned());
                }
            }
            (_, c) => field.push(c),
        }
        at_field_start = false;
    }
    if quoted {
        return Err("an unterminated quoted field".to_owned());
    }
    fields.push(field);
    Ok(fields)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_round_trip_through_quoting() {
        let mut csv = Csv::new(&["name", "value"]);
        csv.row(["a, \"b\"".to_owned(), "1.5".to_owned()]);
        let text = csv.into_string();
        let line = text.lines().nth(1).unwrap();
        assert_eq!(line, "\"a, \"\"b\"\"\",1.5");
        assert_eq!(split_line(line).unwrap(), ["a, \"b\"", "1.5"]);
        assert_eq!(split_line("1,,3").unwrap(), ["1", "", "3"]);
    }

    #[test]
    fn malformed_quotes_are_errors() {
        assert!(split_line("\"open,1").is_err());
        assert!(split_line("a\"b,1").is_err());
        assert!(split_line("\"a\"b,1").is_err());
    }
}
