//! Reading a scenario's values: numbers, `[time, value]` knots, input profiles, state
//! vectors, each checked (finite, in range, the right shape), every error pointing at its
//! place in the file ([`Ctx::err`]).

use crate::Error;
use crate::text::{clip, clip_quoted};
use maarco_generated::model::{InputKind, ModelInfo};
use maarco_sim::profiles::{InputProfile, Profile};
use std::ops::Range;
use toml::Spanned;

/// 1-based line and column of a byte offset.
pub(super) fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
    (line, col)
}

/// The file being read, for messages: its name as given and its text.
pub(super) struct Ctx<'a> {
    pub(super) file: &'a str,
    pub(super) src: &'a str,
}

impl Ctx<'_> {
    pub(super) fn err(&self, span: Range<usize>, key: &str, message: impl Into<String>) -> Error {
        let (line, column) = line_col(self.src, span.start);
        // A key or value the user wrote is echoed cut, never whole (a 16 MB key).
        Error::Scenario {
            file: self.file.to_string(),
            line,
            column,
            key: clip(key).into_owned(),
            message: clip_quoted(&message.into()),
        }
    }

    pub(super) fn finite(&self, v: &Spanned<f64>, key: &str) -> Result<f64, Error> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(v.span(), key, format!("non-finite number {x:?}")))
        }
    }

    pub(super) fn number(
        &self,
        v: &toml::Value,
        span: Range<usize>,
        key: &str,
    ) -> Result<f64, Error> {
        let x = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(self.err(
                    span,
                    key,
                    format!("expected a number, found {}", other.type_str()),
                ));
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(span, key, format!("non-finite number {x:?}")))
        }
    }

    /// `max_steps`: a whole number of steps, at least 1, written as an integer or as a
    /// float with no fraction (`1e6`, as the documentation writes the default).
    pub(super) fn step_count(&self, v: &Spanned<toml::Value>) -> Result<usize, Error> {
        let err = |m: String| self.err(v.span(), "max_steps", m);
        let n = match v.get_ref() {
            toml::Value::Integer(i) => *i as f64,
            toml::Value::Float(x) if x.is_finite() && x.fract() == 0.0 => *x,
            toml::Value::Float(x) => {
                return Err(err(format!(
                    "expected an integer (a whole number of steps), found {x:?}"
                )));
            }
            other => {
                return Err(err(format!(
                    "expected an integer, found {}",
                    other.type_str()
                )));
            }
        };
        if n < 1.0 {
            return Err(err(format!("must be at least 1, found {n}")));
        }
        // Beyond 2^53 steps is beyond any run; usize holds what f64 holds whole.
        if n > 9.007_199_254_740_992e15 {
            return Err(err(format!("at most 2^53 steps, found {n:e}")));
        }
        Ok(n as usize)
    }

    /// `[[t, v], ...]` with finite numbers and strictly increasing times.
    pub(super) fn points(
        &self,
        v: &toml::Value,
        span: Range<usize>,
        key: &str,
    ) -> Result<Vec<(f64, f64)>, Error> {
        let toml::Value::Array(rows) = v else {
            return Err(self.err(
                span,
                key,
                format!(
                    "expected an array of [time, value] pairs, found {}",
                    v.type_str()
                ),
            ));
        };
        if rows.is_empty() {
            return Err(self.err(span, key, "needs at least one [time, value] pair"));
        }
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(rows.len());
        for (i, r) in rows.iter().enumerate() {
            let k = format!("{key}[{i}]");
            let pair = match r {
                toml::Value::Array(p) if p.len() == 2 => (
                    self.number(&p[0], span.clone(), &k)?,
                    self.number(&p[1], span.clone(), &k)?,
                ),
                _ => return Err(self.err(span, &k, "expected a [time, value] pair")),
            };
            if let Some(last) = out.last()
                && pair.0 <= last.0
            {
                return Err(self.err(span, &k, "times must be strictly increasing"));
            }
            out.push(pair);
        }
        Ok(out)
    }

    pub(super) fn profile(
        &self,
        v: &toml::Value,
        span: Range<usize>,
        key: &str,
        smooth_only: bool,
    ) -> Result<Profile, Error> {
        let p = match v {
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                Profile::Constant(self.number(v, span.clone(), key)?)
            }
            toml::Value::Table(t) if t.len() == 1 => {
                let (kind, body) = t.iter().next().expect("one entry");
                let k = format!("{key}.{kind}");
                match kind.as_str() {
                    "constant" => Profile::Constant(self.number(body, span.clone(), &k)?),
                    "step" => Profile::Step(self.points(body, span.clone(), &k)?),
                    "table" => Profile::Table(self.points(body, span.clone(), &k)?),
                    "smooth" => Profile::Smooth(self.points(body, span.clone(), &k)?),
                    "sine" => {
                        let toml::Value::Table(s) = body else {
                            return Err(self.err(
                                span,
                                &k,
                                "expected a table {amplitude, frequency, phase, offset}",
                            ));
                        };
                        let mut f = [0.0; 4];
                        for (name, val) in s {
                            let i = ["amplitude", "frequency", "phase", "offset"]
                                .iter()
                                .position(|n| n == name)
                                .ok_or_else(|| {
                                    self.err(
                                        span.clone(),
                                        &format!("{k}.{name}"),
                                        "unknown key, expected one of amplitude, frequency, phase, offset",
                                    )
                                })?;
                            f[i] = self.number(val, span.clone(), &format!("{k}.{name}"))?;
                        }
                        for req in ["amplitude", "frequency"] {
                            if !s.contains_key(req) {
                                return Err(self.err(span, &format!("{k}.{req}"), "missing"));
                            }
                        }
                        Profile::Sine {
                            amplitude: f[0],
                            frequency: f[1],
                            phase: f[2],
                            offset: f[3],
                        }
                    }
                    _ => {
                        return Err(self.err(
                            span,
                            &k,
                            "unknown profile kind, expected one of constant, step, table, smooth, sine",
                        ));
                    }
                }
            }
            _ => {
                return Err(self.err(
                    span,
                    key,
                    format!("expected a number or a one-key profile table (constant, step, table, smooth, sine), found {}", v.type_str()),
                ));
            }
        };
        if smooth_only && !p.is_smooth() {
            return Err(self.err(
                span,
                key,
                "prescribed motion needs analytic first and second derivatives: use a number, constant, smooth or sine",
            ));
        }
        Ok(p)
    }

    /// The profile of input `info.inputs[k]` from its TOML value.
    pub(super) fn input(
        &self,
        info: &ModelInfo,
        k: usize,
        v: &Spanned<toml::Value>,
    ) -> Result<InputProfile, Error> {
        let input = &info.inputs[k];
        let key = format!("inputs.{}", input.name);
        match input.kind {
            InputKind::Vector => {
                let toml::Value::Array(items) = v.get_ref() else {
                    return Err(self.err(
                        v.span(),
                        &key,
                        format!(
                            "expected 3 O-components (numbers or profiles), found {}",
                            v.get_ref().type_str()
                        ),
                    ));
                };
                if items.len() != 3 {
                    return Err(self.err(
                        v.span(),
                        &key,
                        format!("expected 3 O-components, found {}", items.len()),
                    ));
                }
                let p = |i: usize| self.profile(&items[i], v.span(), &format!("{key}[{i}]"), false);
                Ok(InputProfile::Vector([p(0)?, p(1)?, p(2)?]))
            }
            InputKind::Prescribed { derivatives } => {
                if derivatives > 2 {
                    return Err(self.err(
                        v.span(),
                        &key,
                        format!("the model needs {derivatives} derivatives of this input; profiles give two"),
                    ));
                }
                let p = self.profile(v.get_ref(), v.span(), &key, derivatives > 0)?;
                Ok(InputProfile::Scalar(p))
            }
            InputKind::Applied => Ok(InputProfile::Scalar(self.profile(
                v.get_ref(),
                v.span(),
                &key,
                false,
            )?)),
        }
    }

    pub(super) fn six(&self, v: &Option<Spanned<Vec<f64>>>, key: &str) -> Result<[f64; 6], Error> {
        let Some(s) = v else {
            return Ok([0.0; 6]);
        };
        let a = s.get_ref();
        if a.len() != 6 {
            return Err(self.err(
                s.span(),
                key,
                format!("expected 6 numbers, found {}", a.len()),
            ));
        }
        let mut out = [0.0; 6];
        for (i, x) in a.iter().enumerate() {
            if !x.is_finite() {
                return Err(self.err(
                    s.span(),
                    &format!("{key}[{i}]"),
                    format!("non-finite number {x:?}"),
                ));
            }
            out[i] = *x;
        }
        Ok(out)
    }
}
