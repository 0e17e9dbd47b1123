//! The result table of a study: one row per run, as Parquet (arrow-rs) and
//! CSV, with its schema (column names, types, units).
//!
//! Columns, in order:
//! ```text
//! run               uint64   run index r, 0 … runs−1
//! <varied fields>   float64 | string | boolean   one per [[vary]] field, named by `name` or path
//! run_seed          uint64   the run's own seed (only with study.run_seed_path)
//! <metrics>         float64 (nullable)   one per [[metric]], null when the run failed
//! status            string   ok | failed | invalid | bad-metric | panicked
//! message           string   empty when ok; the error or the bad metric otherwise
//! steps             uint64 (nullable)    stats.steps of the result, when it has one
//! rhs_evaluations   uint64 (nullable)    stats.rhs_evaluations, when it has one
//! ```
//! The Parquet file is deterministic: rows sorted by `run`, row groups of
//! [`ROW_GROUP_ROWS`] rows, no compression, a fixed `created_by`, and
//! key–value metadata that depend only on the plan (`geardyn.study`,
//! `geardyn.fingerprint`, `geardyn.version`, `geardyn.schema`), so the same
//! rows give the same bytes however they were computed.
use crate::{Error, Result};
use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};
use std::collections::HashMap;
use std::sync::Arc;

/// Rows per Parquet row group (fixed, so the bytes do not depend on how the
/// rows were gathered).
pub const ROW_GROUP_ROWS: usize = 65_536;

/// A column's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ColumnKind {
    /// Unsigned 64-bit integer.
    UInt64,
    /// IEEE 754 double.
    Float64,
    /// UTF-8 string.
    Utf8,
    /// Boolean.
    Boolean,
}

/// One column of the table's schema.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ColumnInfo {
    /// Name.
    pub name: String,
    /// Type.
    pub kind: ColumnKind,
    /// Whether nulls occur.
    pub nullable: bool,
    /// Unit (empty when dimensionless or not a quantity).
    pub unit: String,
    /// What it is.
    pub description: String,
}

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Null (a metric of a failed run, an absent counter).
    Null,
    /// An unsigned integer.
    UInt(u64),
    /// A number.
    Float(f64),
    /// A string.
    Text(String),
    /// A boolean.
    Bool(bool),
}

impl Cell {
    /// Bit-exact equality (`NaN` equals `NaN` with the same bits).
    pub fn same(&self, other: &Cell) -> bool {
        match (self, other) {
            (Cell::Float(a), Cell::Float(b)) => a.to_bits() == b.to_bits(),
            _ => self == other,
        }
    }
}

/// The table: schema, metadata and rows (each a `Vec<Cell>` in column order,
/// the first cell the run index).
#[derive(Debug, Clone, PartialEq)]
pub struct StudyTable {
    /// Columns.
    pub columns: Vec<ColumnInfo>,
    /// Key–value metadata written into the Parquet footer.
    pub metadata: Vec<(String, String)>,
    /// Rows.
    pub rows: Vec<Vec<Cell>>,
}

fn io(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Model {
        context: "study table".into(),
        message: format!("{what}: {e}"),
    }
}

fn data_type(k: ColumnKind) -> DataType {
    match k {
        ColumnKind::UInt64 => DataType::UInt64,
        ColumnKind::Float64 => DataType::Float64,
        ColumnKind::Utf8 => DataType::Utf8,
        ColumnKind::Boolean => DataType::Boolean,
    }
}

impl StudyTable {
    /// Sorts the rows by run index (the first cell).
    pub fn sort(&mut self) {
        self.rows.sort_by_key(|r| match r.first() {
            Some(Cell::UInt(i)) => *i,
            _ => u64::MAX,
        });
    }

    /// The run index of every row.
    pub fn run_indices(&self) -> Vec<u64> {
        self.rows
            .iter()
            .map(|r| match r.first() {
                Some(Cell::UInt(i)) => *i,
                _ => u64::MAX,
            })
            .collect()
    }

    /// A metadata value.
    pub fn meta(&self, key: &str) -> Option<&str> {
        self.metadata
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The column called `name`, as cells.
    pub fn column(&self, name: &str) -> Option<Vec<&Cell>> {
        let j = self.columns.iter().position(|c| c.name == name)?;
        Some(self.rows.iter().map(|r| &r[j]).collect())
    }

    /// Bit-exact equality of the schema, metadata and cells.
    pub fn same(&self, other: &StudyTable) -> bool {
        self.columns == other.columns
            && self.metadata == other.metadata
            && self.rows.len() == other.rows.len()
            && self
                .rows
                .iter()
                .zip(&other.rows)
                .all(|(a, b)| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.same(y)))
    }

    fn arrow_schema(&self) -> Arc<Schema> {
        let fields: Vec<Field> = self
            .columns
            .iter()
            .map(|c| {
                let mut m = HashMap::new();
                if !c.unit.is_empty() {
                    m.insert("unit".to_string(), c.unit.clone());
                }
                Field::new(&c.name, data_type(c.kind), c.nullable).with_metadata(m)
            })
            .collect();
        Arc::new(Schema::new(fields))
    }

    fn batch(&self, rows: &[Vec<Cell>]) -> Result<RecordBatch> {
        let mut arrays: Vec<ArrayRef> = Vec::with_capacity(self.columns.len());
        for (j, c) in self.columns.iter().enumerate() {
            let cells = rows.iter().map(|r| &r[j]);
            let bad = |cell: &Cell| {
                io(
                    "row",
                    format!("column {} ({:?}) holds {cell:?}", c.name, c.kind),
                )
            };
            let a: ArrayRef = match c.kind {
                ColumnKind::UInt64 => Arc::new(
                    cells
                        .map(|x| match x {
                            Cell::UInt(v) => Ok(Some(*v)),
                            Cell::Null => Ok(None),
                            o => Err(bad(o)),
                        })
                        .collect::<Result<UInt64Array>>()?,
                ),
                ColumnKind::Float64 => Arc::new(
                    cells
                        .map(|x| match x {
                            Cell::Float(v) => Ok(Some(*v)),
                            Cell::Null => Ok(None),
                            o => Err(bad(o)),
                        })
                        .collect::<Result<Float64Array>>()?,
                ),
                ColumnKind::Utf8 => Arc::new(
                    cells
                        .map(|x| match x {
                            Cell::Text(v) => Ok(Some(v.clone())),
                            Cell::Null => Ok(None),
                            o => Err(bad(o)),
                        })
                        .collect::<Result<StringArray>>()?,
                ),
                ColumnKind::Boolean => Arc::new(
                    cells
                        .map(|x| match x {
                            Cell::Bool(v) => Ok(Some(*v)),
                            Cell::Null => Ok(None),
                            o => Err(bad(o)),
                        })
                        .collect::<Result<BooleanArray>>()?,
                ),
            };
            arrays.push(a);
        }
        RecordBatch::try_new(self.arrow_schema(), arrays).map_err(|e| io("record batch", e))
    }

    /// The table as Parquet bytes (deterministic; see the module docs).
    pub fn to_parquet(&self) -> Result<Vec<u8>> {
        use parquet::arrow::ArrowWriter;
        use parquet::file::metadata::KeyValue;
        use parquet::file::properties::WriterProperties;
        let schema = self.arrow_schema();
        let mut meta: Vec<KeyValue> = self
            .metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        meta.push(KeyValue::new(
            "geardyn.schema".to_string(),
            serde_json::to_string(&self.columns).unwrap_or_default(),
        ));
        let props = WriterProperties::builder()
            .set_created_by(format!("geardyn {}", env!("CARGO_PKG_VERSION")))
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .set_key_value_metadata(Some(meta))
            .build();
        let mut buf = Vec::new();
        let mut w = ArrowWriter::try_new(&mut buf, schema, Some(props))
            .map_err(|e| io("parquet writer", e))?;
        for chunk in self.rows.chunks(ROW_GROUP_ROWS) {
            w.write(&self.batch(chunk)?)
                .map_err(|e| io("parquet write", e))?;
        }
        if self.rows.is_empty() {
            w.write(&self.batch(&[])?)
                .map_err(|e| io("parquet write", e))?;
        }
        w.close().map_err(|e| io("parquet close", e))?;
        Ok(buf)
    }

    /// Reads a table written by [`to_parquet`](Self::to_parquet) (the schema
    /// and units come from the `geardyn.schema` metadata).
    pub fn from_parquet(bytes: &[u8]) -> Result<Self> {
        use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
        let data = bytes::Bytes::from(bytes.to_vec());
        let builder =
            ParquetRecordBatchReaderBuilder::try_new(data).map_err(|e| io("parquet read", e))?;
        let kv = builder
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .cloned()
            .unwrap_or_default();
        let mut columns: Option<Vec<ColumnInfo>> = None;
        let mut metadata = Vec::new();
        for e in kv {
            let v = e.value.unwrap_or_default();
            if e.key == "geardyn.schema" {
                columns = Some(serde_json::from_str(&v).map_err(|e| io("geardyn.schema", e))?);
            } else if e.key.starts_with("geardyn.") {
                metadata.push((e.key, v));
            }
        }
        let columns = columns.ok_or_else(|| io("parquet read", "no geardyn.schema metadata"))?;
        let reader = builder.build().map_err(|e| io("parquet read", e))?;
        let mut rows: Vec<Vec<Cell>> = Vec::new();
        for batch in reader {
            let batch = batch.map_err(|e| io("parquet read", e))?;
            if batch.num_columns() != columns.len() {
                return Err(io(
                    "parquet read",
                    "column count differs from geardyn.schema",
                ));
            }
            let start = rows.len();
            rows.extend((0..batch.num_rows()).map(|_| Vec::with_capacity(columns.len())));
            for (j, c) in columns.iter().enumerate() {
                let a = batch.column(j);
                let wrong = || {
                    io(
                        "parquet read",
                        format!("column {} is not {:?}", c.name, c.kind),
                    )
                };
                macro_rules! fill {
                    ($t:ty, $cell:expr) => {{
                        let a = a.as_any().downcast_ref::<$t>().ok_or_else(wrong)?;
                        for i in 0..a.len() {
                            rows[start + i].push(if a.is_null(i) {
                                Cell::Null
                            } else {
                                $cell(a, i)
                            });
                        }
                    }};
                }
                match c.kind {
                    ColumnKind::UInt64 => {
                        fill!(UInt64Array, |a: &UInt64Array, i| Cell::UInt(a.value(i)))
                    }
                    ColumnKind::Float64 => {
                        fill!(Float64Array, |a: &Float64Array, i| Cell::Float(a.value(i)))
                    }
                    ColumnKind::Utf8 => fill!(StringArray, |a: &StringArray, i| Cell::Text(
                        a.value(i).to_string()
                    )),
                    ColumnKind::Boolean => {
                        fill!(BooleanArray, |a: &BooleanArray, i| Cell::Bool(a.value(i)))
                    }
                }
            }
        }
        metadata.sort();
        Ok(StudyTable {
            columns,
            metadata,
            rows,
        })
    }

    /// The table as CSV: a header row, then one row per run. Numbers with
    /// full round-trip precision (`NaN`, `inf` as written by Rust), nulls
    /// empty, strings quoted when they hold a comma, quote or line break.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let quote = |s: &str| {
            if s.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.to_string()
            }
        };
        let header: Vec<String> = self.columns.iter().map(|c| quote(&c.name)).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r
                .iter()
                .map(|c| match c {
                    Cell::Null => String::new(),
                    Cell::UInt(v) => v.to_string(),
                    Cell::Float(v) => format!("{v:?}"),
                    Cell::Text(s) => quote(s),
                    Cell::Bool(b) => b.to_string(),
                })
                .collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder, a
/// sync and a rename: a reader (or a resumed study) sees the whole file or none.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dir.join(format!(".tmp-{}-{name}", std::process::id()));
    let fail = |what: &str, e: std::io::Error| io(&format!("{what} {}", path.display()), e);
    {
        let mut f = std::fs::File::create(&tmp).map_err(|e| fail("cannot create", e))?;
        f.write_all(bytes).map_err(|e| fail("cannot write", e))?;
        f.sync_all().map_err(|e| fail("cannot sync", e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| fail("cannot rename onto", e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> StudyTable {
        let c = |name: &str, kind, nullable| ColumnInfo {
            name: name.into(),
            kind,
            nullable,
            unit: if kind == ColumnKind::Float64 {
                "m".into()
            } else {
                String::new()
            },
            description: String::new(),
        };
        StudyTable {
            columns: vec![
                c("run", ColumnKind::UInt64, false),
                c("x", ColumnKind::Float64, true),
                c("label", ColumnKind::Utf8, false),
                c("flag", ColumnKind::Boolean, true),
            ],
            metadata: vec![("geardyn.study".into(), "t".into())],
            rows: vec![
                vec![
                    Cell::UInt(0),
                    Cell::Float(0.1),
                    Cell::Text("a,\"b\"".into()),
                    Cell::Bool(true),
                ],
                vec![
                    Cell::UInt(1),
                    Cell::Null,
                    Cell::Text(String::new()),
                    Cell::Null,
                ],
                vec![
                    Cell::UInt(2),
                    Cell::Float(f64::NAN),
                    Cell::Text("ok".into()),
                    Cell::Bool(false),
                ],
            ],
        }
    }

    #[test]
    fn parquet_round_trips_bit_for_bit_and_is_deterministic() {
        let t = table();
        let bytes = t.to_parquet().unwrap();
        assert_eq!(bytes, t.to_parquet().unwrap());
        let back = StudyTable::from_parquet(&bytes).unwrap();
        assert!(back.same(&t), "{back:?}");
        assert_eq!(&bytes[..4], b"PAR1");
        let csv = t.to_csv();
        assert_eq!(
            csv,
            "run,x,label,flag\n0,0.1,\"a,\"\"b\"\"\",true\n1,,,\n2,NaN,ok,false\n"
        );
    }
}
