//! A result CSV of `qcar run` or `qcar simulate` (fmpy's format): a header of names, quoted
//! or not, `time` first; then one row per output point, numbers (Booleans 0/1) or quoted text
//! (String outputs). A name may carry its unit in brackets after a space, `"zs [m]"`, as some
//! tools write them.

use std::path::Path;

use anyhow::{Context, bail};

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Numbers(Vec<f64>),
    /// A String output: nothing to plot.
    Text,
}

/// One column of the result (not the time).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// As the header names it, without a bracketed unit.
    pub name: String,
    /// The unit the header gives, `zs [m]`.
    pub unit: Option<String>,
    pub values: Values,
}

/// A read result.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultFile {
    /// s.
    pub time: Vec<f64>,
    pub columns: Vec<Column>,
}

impl ResultFile {
    /// Reads `path`, saying what is wrong when it is not a result.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        let not_result = |why: String| {
            anyhow::anyhow!(
                "{} is not a result of `qcar run` or `qcar simulate`: {why}",
                path.display()
            )
        };
        let text = String::from_utf8(bytes).map_err(|_| not_result("it is not text".into()))?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| not_result("it is empty".into()))?;
        let names = split(header).map_err(|m| not_result(format!("line 1: {m}")))?;
        match names.first().map(|n| n.trim()) {
            Some("time") => {}
            first => {
                let first = first.unwrap_or_default();
                bail!(not_result(format!(
                    "its first column is `{first}`, not `time`"
                )))
            }
        }
        let mut time = Vec::new();
        let mut cells: Vec<Vec<Cell>> = vec![Vec::new(); names.len() - 1];
        for (index, line) in lines {
            let at = |m: String| not_result(format!("line {}: {m}", index + 1));
            let fields = split(line).map_err(at)?;
            if fields.len() != names.len() {
                let m = format!("{} fields, the header has {}", fields.len(), names.len());
                return Err(at(m));
            }
            let t = fields[0]
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|t| t.is_finite())
                .ok_or_else(|| at(format!("the time `{}` is not a number", fields[0])))?;
            time.push(t);
            for (column, field) in cells.iter_mut().zip(&fields[1..]) {
                column.push(Cell::of(field));
            }
        }
        if time.is_empty() {
            bail!(not_result("it has a header but no rows".into()));
        }
        let columns = names[1..]
            .iter()
            .zip(cells)
            .map(|(name, cells)| column(name, cells))
            .collect();
        Ok(Self { time, columns })
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// Every name, time first (for messages).
    pub fn names(&self) -> Vec<&str> {
        std::iter::once("time")
            .chain(self.columns.iter().map(|c| c.name.as_str()))
            .collect()
    }
}

/// A field: a number, or text (quoted in the file, or not a number).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Number(f64),
    Text,
}

impl Cell {
    fn of(field: &Field) -> Self {
        match field.quoted {
            true => Self::Text,
            false => field.text.trim().parse().map_or(Self::Text, Self::Number),
        }
    }
}

fn column(header: &Field, cells: Vec<Cell>) -> Column {
    let (name, unit) = name_and_unit(header.text.trim());
    let numbers: Option<Vec<f64>> = cells
        .iter()
        .map(|c| match c {
            Cell::Number(v) => Some(*v),
            Cell::Text => None,
        })
        .collect();
    Column {
        name,
        unit,
        values: numbers.map_or(Values::Text, Values::Numbers),
    }
}

/// `zs [m]` -> (`zs`, `m`); a name without a space before its brackets (`x[1]`) is a name.
fn name_and_unit(header: &str) -> (String, Option<String>) {
    if let Some(open) = header.rfind(" [")
        && header.ends_with(']')
    {
        let unit = header[open + 2..header.len() - 1].trim();
        let name = header[..open].trim_end();
        if !unit.is_empty() && !name.is_empty() {
            return (name.to_owned(), Some(unit.to_owned()));
        }
    }
    (header.to_owned(), None)
}

/// A field of a line and whether it was quoted.
#[derive(Debug, Clone, PartialEq)]
struct Field {
    text: String,
    quoted: bool,
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::ops::Deref for Field {
    type Target = str;
    fn deref(&self) -> &str {
        &self.text
    }
}

/// The comma-separated fields of a line; a field may be quoted, with `""` for a quote.
fn split(line: &str) -> Result<Vec<Field>, String> {
    let mut fields = Vec::new();
    let mut chars = line.trim_end_matches('\r').chars().peekable();
    loop {
        while chars.peek() == Some(&' ') {
            chars.next();
        }
        let mut field = Field {
            text: String::new(),
            quoted: false,
        };
        if chars.peek() == Some(&'"') {
            chars.next();
            field.quoted = true;
            loop {
                match chars.next() {
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        field.text.push('"');
                    }
                    Some('"') => break,
                    Some(c) => field.text.push(c),
                    None => return Err(format!("field {} has no closing quote", fields.len() + 1)),
                }
            }
            while chars.peek().is_some_and(|c| *c != ',') {
                if chars.next().is_some_and(|c| !c.is_whitespace()) {
                    return Err(format!(
                        "text after the quote of field {}",
                        fields.len() + 1
                    ));
                }
            }
        } else {
            while let Some(c) = chars.next_if(|c| *c != ',') {
                field.text.push(c);
            }
        }
        fields.push(field);
        if chars.next().is_none() {
            return Ok(fields);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{ResultFile, Values, name_and_unit, split};

    #[test]
    fn quoted_fields_may_hold_commas_and_quotes() {
        let fields = split(r#""time", "a,b" ,"say ""hi""",3.5"#).unwrap();
        let texts: Vec<&str> = fields.iter().map(|f| f.text.as_str()).collect();
        assert_eq!(texts, ["time", "a,b", "say \"hi\"", "3.5"]);
        assert!(fields[1].quoted && !fields[3].quoted);
        assert!(split(r#""open"#).is_err());
    }

    #[test]
    fn a_bracketed_unit_after_a_space_is_the_unit() {
        assert_eq!(name_and_unit("zs [m]"), ("zs".into(), Some("m".into())));
        assert_eq!(name_and_unit("x[1]"), ("x[1]".into(), None));
        assert_eq!(name_and_unit("plant.zs"), ("plant.zs".into(), None));
    }

    #[test]
    fn text_columns_are_kept_apart_from_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        std::fs::write(
            &path,
            "\"time\",\"x [m]\",\"s\"\n0,1.5,\"Euler\"\n0.1,2,\"Euler\"\n",
        )
        .unwrap();
        let result = ResultFile::read(&path).unwrap();
        assert_eq!(result.time, [0.0, 0.1]);
        assert_eq!(result.columns[0].values, Values::Numbers(vec![1.5, 2.0]));
        assert_eq!(result.columns[0].unit.as_deref(), Some("m"));
        assert_eq!(result.columns[1].values, Values::Text);
    }

    #[test]
    fn a_file_without_time_first_is_not_a_result() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        std::fs::write(&path, "a,b\n1,2\n").unwrap();
        let message = ResultFile::read(&path).unwrap_err().to_string();
        assert!(
            message.contains("not a result") && message.contains("`a`"),
            "{message}"
        );
        std::fs::write(&path, "time,b\n").unwrap();
        let message = ResultFile::read(&path).unwrap_err().to_string();
        assert!(message.contains("no rows"), "{message}");
        std::fs::write(&path, "time,b\n0,1\n1\n").unwrap();
        let message = ResultFile::read(&path).unwrap_err().to_string();
        assert!(
            message.contains("line 3: 1 fields, the header has 2"),
            "{message}"
        );
    }
}
