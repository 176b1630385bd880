//! `FIT.svg`: each measured column and the fitted run against time, and the residuals
//! divided by each column's noise; and how it is written beside `FIT.json`.

use crate::Error;
use crate::output::report::figure::{PALETTE, Panel, PanelKind, Series, draw_figure};
use maarco_generated::model::ModelInfo;
use maarco_sim::fit::{Data, Fit};
use plotters::style::RGBColor;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The figure of a fit.
pub fn draw(
    scenario: &str,
    d: &Data,
    f: &Fit,
    columns: &[&str],
    info: &ModelInfo,
) -> Result<String, String> {
    let nc = d.columns.len();
    let unit = |c: usize| {
        let all: Vec<&str> = info
            .coordinates
            .iter()
            .chain(info.speeds)
            .map(|s| s.unit)
            .collect();
        all[c]
    };
    let mut panels = Vec::new();
    for (k, name) in columns.iter().enumerate() {
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            d.times
                .iter()
                .enumerate()
                .map(|(i, &t)| (t, v[i * nc + k]))
                .collect()
        };
        panels.push(Panel {
            title: format!("{name}: measured and fitted"),
            x_label: "t [s]".into(),
            y_label: format!("{name} [{}]", unit(d.columns[k])),
            kind: PanelKind::Time,
            series: vec![
                Series {
                    name: "measured".into(),
                    color: RGBColor(150, 150, 150),
                    width: 1,
                    points: pts(&d.values),
                },
                Series {
                    name: "fitted".into(),
                    color: PALETTE[0],
                    width: 2,
                    points: pts(&f.fitted),
                },
            ],
        });
    }
    let residuals: Vec<Series> = columns
        .iter()
        .enumerate()
        .map(|(k, name)| Series {
            name: (*name).to_string(),
            color: PALETTE[k % PALETTE.len()],
            width: 1,
            points: d
                .times
                .iter()
                .enumerate()
                .map(|(i, &t)| {
                    (
                        t,
                        (d.values[i * nc + k] - f.fitted[i * nc + k]) / f.sigma[k],
                    )
                })
                .collect(),
        })
        .collect();
    panels.push(Panel {
        title: "residuals / sigma".into(),
        x_label: "t [s]".into(),
        y_label: "(measured - fitted) / sigma [-]".into(),
        kind: PanelKind::Time,
        series: residuals,
    });
    let title = format!(
        "maarco fit of {scenario}: {}",
        f.names
            .iter()
            .zip(&f.estimate)
            .map(|(n, e)| format!("{n} = {e:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    draw_figure(&title, &panels, 2, 260).map(|fig| fig.svg)
}

/// The figure's file: written only where nothing is, or over the figure a fit wrote
/// beside the same JSON (that JSON, written by maarco, names it under `figure`).
pub struct SvgFile {
    path: PathBuf,
}

impl SvgFile {
    /// Check that `svg` may be written (beside `json`), none of `inputs`.
    pub fn check(svg: &Path, json: &Path, inputs: &[&Path]) -> Result<SvgFile, Error> {
        let f = SvgFile {
            path: svg.to_path_buf(),
        };
        f.replaceable(json, inputs)?;
        Ok(f)
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Its file name.
    pub fn name(&self) -> String {
        self.path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    fn replaceable(&self, json: &Path, inputs: &[&Path]) -> Result<(), Error> {
        let m = match std::fs::symlink_metadata(&self.path) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(source) => {
                return Err(Error::Io {
                    path: self.path.clone(),
                    source,
                });
            }
        };
        if m.file_type().is_symlink() {
            return Err(Error::Symlink(self.path.clone()));
        }
        if !m.is_file() || inputs.iter().any(|p| same_file(p, &self.path)) {
            return Err(Error::UserFile(self.path.clone()));
        }
        let ours = std::fs::read(json)
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .is_some_and(|v| {
                v.get(crate::output::WRITTEN_BY)
                    .and_then(|s| s.as_str())
                    .is_some_and(|s| s.starts_with("maarco "))
                    && v.get("figure").and_then(|s| s.as_str()) == Some(&self.name())
            });
        if ours {
            Ok(())
        } else {
            Err(Error::UserFile(self.path.clone()))
        }
    }

    /// Write `contents` to a temporary file beside it, synced, renamed into place.
    pub fn write(&self, contents: &[u8]) -> Result<(), Error> {
        let dir = match self.path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let err = |source: std::io::Error| Error::Io {
            path: self.path.clone(),
            source,
        };
        let mut tmp = tempfile::Builder::new()
            .prefix(&format!(".{}.", self.name()))
            .suffix(".tmp")
            .tempfile_in(&dir)
            .map_err(err)?;
        tmp.write_all(contents).map_err(err)?;
        tmp.as_file().sync_all().map_err(err)?;
        if std::fs::symlink_metadata(&self.path).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(Error::Symlink(self.path.clone()));
        }
        tmp.persist(&self.path).map_err(|e| err(e.error))?;
        Ok(())
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}
