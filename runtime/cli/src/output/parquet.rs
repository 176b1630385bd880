//! Tables in Apache Parquet files: flat columns of 64-bit integers, nullable doubles and
//! UTF-8 text, written a row group per [`Batch`] ([`TableWriter`]) and read back a row
//! group at a time ([`TableReader`]), with string key-value metadata in the footer.
//!
//! Through the `parquet` crate's own column writers and readers, without its Arrow layer:
//! the Arrow crates tripled the build's CPU time for nothing a flat table needs
//! (BENCHMARKS.md, "Sweeps"). Uncompressed (doubles barely compress), dictionary-encoded
//! where it pays (the `status` column), with column statistics; pyarrow, pandas and
//! DuckDB read it as it is.

use ::parquet::basic::{LogicalType, Repetition, Type as Physical};
use ::parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use ::parquet::file::metadata::KeyValue;
use ::parquet::file::properties::WriterProperties;
use ::parquet::file::reader::{FileReader, SerializedFileReader};
use ::parquet::file::writer::SerializedFileWriter;
use ::parquet::schema::types::{Type, TypePtr};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::sync::Arc;

/// A column's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A 64-bit integer, never null.
    Int64,
    /// A double, or null.
    Double,
    /// UTF-8 text, never null.
    Text,
}

/// A column: its name and type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// Its name.
    pub name: String,
    /// Its type.
    pub kind: Kind,
}

impl Column {
    /// A column `name` of `kind`.
    pub fn new(name: impl Into<String>, kind: Kind) -> Column {
        Column {
            name: name.into(),
            kind,
        }
    }
}

/// One column's values.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Of an [`Kind::Int64`] column.
    Int64(Vec<i64>),
    /// Of a [`Kind::Double`] column.
    Double(Vec<Option<f64>>),
    /// Of a [`Kind::Text`] column.
    Text(Vec<String>),
}

impl Values {
    /// No values, of `kind`.
    pub fn empty(kind: Kind) -> Values {
        match kind {
            Kind::Int64 => Values::Int64(Vec::new()),
            Kind::Double => Values::Double(Vec::new()),
            Kind::Text => Values::Text(Vec::new()),
        }
    }

    /// The number of values.
    pub fn len(&self) -> usize {
        match self {
            Values::Int64(v) => v.len(),
            Values::Double(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    /// True when there is none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn kind(&self) -> Kind {
        match self {
            Values::Int64(_) => Kind::Int64,
            Values::Double(_) => Kind::Double,
            Values::Text(_) => Kind::Text,
        }
    }
}

/// Rows as columns, in a table's column order: one row group of a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// One entry per column.
    pub columns: Vec<Values>,
}

impl Batch {
    /// An empty batch for `columns`.
    pub fn new(columns: &[Column]) -> Batch {
        Batch {
            columns: columns.iter().map(|c| Values::empty(c.kind)).collect(),
        }
    }

    /// The number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Values::len)
    }
}

/// A table failed to be written or read: the `parquet` crate's message.
pub type TableError = parquet::errors::ParquetError;

fn schema(columns: &[Column]) -> Result<TypePtr, TableError> {
    let fields = columns
        .iter()
        .map(|c| {
            let (physical, repetition, logical) = match c.kind {
                Kind::Int64 => (Physical::INT64, Repetition::REQUIRED, None),
                Kind::Double => (Physical::DOUBLE, Repetition::OPTIONAL, None),
                Kind::Text => (
                    Physical::BYTE_ARRAY,
                    Repetition::REQUIRED,
                    Some(LogicalType::String),
                ),
            };
            Type::primitive_type_builder(&c.name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Arc::new(
        Type::group_type_builder("schema")
            .with_fields(fields)
            .build()?,
    ))
}

/// A Parquet file being written, a row group per [`TableWriter::write`].
pub struct TableWriter<W: Write + Send> {
    inner: SerializedFileWriter<W>,
    columns: Vec<Column>,
}

impl<W: Write + Send> TableWriter<W> {
    /// Start a file of `columns` into `out`, with `metadata` (key, value) in its footer
    /// and `created_by` as its writer.
    pub fn new(
        out: W,
        columns: &[Column],
        metadata: &[(String, String)],
        created_by: &str,
    ) -> Result<TableWriter<W>, TableError> {
        let kv = metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        let props = WriterProperties::builder()
            .set_created_by(created_by.to_string())
            .set_key_value_metadata(Some(kv))
            .build();
        Ok(TableWriter {
            inner: SerializedFileWriter::new(out, schema(columns)?, Arc::new(props))?,
            columns: columns.to_vec(),
        })
    }

    /// The columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Write `batch` as one row group (nothing for an empty batch).
    pub fn write(&mut self, batch: &Batch) -> Result<(), TableError> {
        if batch.columns.len() != self.columns.len() {
            return Err(TableError::General(format!(
                "a batch of {} columns for a table of {}",
                batch.columns.len(),
                self.columns.len()
            )));
        }
        let rows = batch.rows();
        if rows == 0 {
            return Ok(());
        }
        let mut group = self.inner.next_row_group()?;
        let mut k = 0;
        while let Some(mut col) = group.next_column()? {
            let values = &batch.columns[k];
            if values.len() != rows || values.kind() != self.columns[k].kind {
                return Err(TableError::General(format!(
                    "column {} has {} values of {:?}, the batch {rows} rows of {:?}",
                    self.columns[k].name,
                    values.len(),
                    values.kind(),
                    self.columns[k].kind
                )));
            }
            match values {
                Values::Int64(v) => {
                    col.typed::<Int64Type>().write_batch(v, None, None)?;
                }
                Values::Double(v) => {
                    let def: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
                    let present: Vec<f64> = v.iter().flatten().copied().collect();
                    col.typed::<DoubleType>()
                        .write_batch(&present, Some(&def), None)?;
                }
                Values::Text(v) => {
                    let bytes: Vec<ByteArray> =
                        v.iter().map(|s| ByteArray::from(s.as_str())).collect();
                    col.typed::<ByteArrayType>()
                        .write_batch(&bytes, None, None)?;
                }
            }
            col.close()?;
            k += 1;
        }
        group.close()?;
        Ok(())
    }

    /// Write the footer; the output.
    pub fn finish(self) -> Result<W, TableError> {
        self.inner.into_inner()
    }
}

/// A Parquet file of flat columns, read a row group at a time.
pub struct TableReader {
    inner: SerializedFileReader<File>,
    columns: Vec<Column>,
}

impl TableReader {
    /// Open `file`; refused if a column is not one of the [`Kind`]s.
    pub fn new(file: File) -> Result<TableReader, TableError> {
        let inner = SerializedFileReader::new(file)?;
        let schema = inner.metadata().file_metadata().schema_descr();
        let mut columns = Vec::with_capacity(schema.num_columns());
        for c in schema.columns() {
            let optional = c.self_type().get_basic_info().repetition() == Repetition::OPTIONAL;
            let kind = match (c.physical_type(), optional) {
                (Physical::INT64, false) => Kind::Int64,
                (Physical::DOUBLE, true) => Kind::Double,
                (Physical::BYTE_ARRAY, false) => Kind::Text,
                (t, _) => {
                    return Err(TableError::General(format!(
                        "column {} is {t:?}{}, not a column maarco writes",
                        c.name(),
                        if optional { " (optional)" } else { "" }
                    )));
                }
            };
            if c.max_rep_level() != 0 || c.path().parts().len() != 1 {
                return Err(TableError::General(format!(
                    "column {} is nested, not a column maarco writes",
                    c.name()
                )));
            }
            columns.push(Column::new(c.name(), kind));
        }
        Ok(TableReader { inner, columns })
    }

    /// The columns.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The footer's key-value metadata.
    pub fn metadata(&self) -> BTreeMap<String, String> {
        self.inner
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .into_iter()
            .flatten()
            .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
            .collect()
    }

    /// The number of rows.
    pub fn rows(&self) -> u64 {
        self.inner.metadata().file_metadata().num_rows().max(0) as u64
    }

    /// The number of row groups.
    pub fn groups(&self) -> usize {
        self.inner.num_row_groups()
    }

    /// Row group `i`, the columns `which` of it (indices into [`TableReader::columns`]),
    /// in that order.
    pub fn read(&self, i: usize, which: &[usize]) -> Result<Batch, TableError> {
        let group = self.inner.get_row_group(i)?;
        let rows = group.metadata().num_rows().max(0) as usize;
        let mut columns = Vec::with_capacity(which.len());
        for &k in which {
            let reader = group.get_column_reader(k)?;
            let values = match self.columns[k].kind {
                Kind::Int64 => {
                    let mut r =
                        parquet::column::reader::get_typed_column_reader::<Int64Type>(reader);
                    let mut v = Vec::with_capacity(rows);
                    r.read_records(rows, None, None, &mut v)?;
                    Values::Int64(v)
                }
                Kind::Double => {
                    let mut r =
                        parquet::column::reader::get_typed_column_reader::<DoubleType>(reader);
                    let (mut def, mut present) =
                        (Vec::with_capacity(rows), Vec::with_capacity(rows));
                    r.read_records(rows, Some(&mut def), None, &mut present)?;
                    let mut it = present.into_iter();
                    Values::Double(
                        def.iter()
                            .map(|&d| if d > 0 { it.next() } else { None })
                            .collect(),
                    )
                }
                Kind::Text => {
                    let mut r =
                        parquet::column::reader::get_typed_column_reader::<ByteArrayType>(reader);
                    let mut v = Vec::with_capacity(rows);
                    r.read_records(rows, None, None, &mut v)?;
                    Values::Text(
                        v.iter()
                            .map(|b| String::from_utf8_lossy(b.data()).into_owned())
                            .collect(),
                    )
                }
            };
            if values.len() != rows {
                return Err(TableError::General(format!(
                    "column {} of row group {i}: {} values for {rows} rows",
                    self.columns[k].name,
                    values.len()
                )));
            }
            columns.push(values);
        }
        Ok(Batch { columns })
    }

    /// Row group `i`, every column.
    pub fn read_all(&self, i: usize) -> Result<Batch, TableError> {
        let all: Vec<usize> = (0..self.columns.len()).collect();
        self.read(i, &all)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_reads_back_as_written() {
        let columns = vec![
            Column::new("run", Kind::Int64),
            Column::new("x", Kind::Double),
            Column::new("status", Kind::Text),
        ];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let meta = vec![("maarco".to_string(), "{\"a\": 1}".to_string())];
        let mut w =
            TableWriter::new(File::create(&path).unwrap(), &columns, &meta, "test").unwrap();
        let a = Batch {
            columns: vec![
                Values::Int64(vec![0, 1, 2]),
                Values::Double(vec![Some(0.1), None, Some(-3e300)]),
                Values::Text(vec!["ok".into(), "failed: é".into(), "ok".into()]),
            ],
        };
        let b = Batch {
            columns: vec![
                Values::Int64(vec![3]),
                Values::Double(vec![Some(f64::MIN_POSITIVE)]),
                Values::Text(vec!["ok".into()]),
            ],
        };
        w.write(&a).unwrap();
        w.write(&Batch::new(&columns)).unwrap();
        w.write(&b).unwrap();
        let bad = Batch {
            columns: vec![Values::Int64(vec![1])],
        };
        assert!(w.write(&bad).is_err());
        w.finish().unwrap();
        let r = TableReader::new(File::open(&path).unwrap()).unwrap();
        assert_eq!(r.columns(), columns);
        assert_eq!(r.rows(), 4);
        assert_eq!(r.groups(), 2);
        assert_eq!(r.metadata(), meta.into_iter().collect());
        assert_eq!(r.read_all(0).unwrap(), a);
        assert_eq!(r.read_all(1).unwrap(), b);
        assert_eq!(r.read(0, &[2]).unwrap().columns, vec![a.columns[2].clone()]);
    }
}
