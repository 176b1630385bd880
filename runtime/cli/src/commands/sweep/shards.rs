//! Which shard a process computes: `--shard I/N`, or from a job array's environment:
//! Slurm's `SLURM_ARRAY_TASK_ID` and `SLURM_ARRAY_TASK_COUNT` (with
//! `SLURM_ARRAY_TASK_MIN` and `SLURM_ARRAY_TASK_STEP`, so `--array=1-8` and
//! `--array=0-14:2` work too), or a Kubernetes Indexed Job's `JOB_COMPLETION_INDEX` with
//! `--shards N` (the Job's `completions`).

use crate::Error;
use maarco_sim::sweep::Shard;

/// `I/N` as `--shard` takes it.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad =
        || format!("--shard takes I/N with 0 <= I < N (shard I of N, from 0), found {text:?}");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (u64, u64) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    Shard::new(i, n).ok_or_else(bad)
}

/// The shard, and where it came from (for the progress line): `--shard` first, then
/// Slurm's variables, then `JOB_COMPLETION_INDEX` with `--shards`; the whole sweep
/// without any. `env` reads a variable.
pub fn resolve(
    shard: Option<&str>,
    shards: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<(Shard, String), Error> {
    let number = |name: &str| -> Result<Option<u64>, Error> {
        match env(name) {
            None => Ok(None),
            Some(v) if v.trim().is_empty() => Ok(None),
            Some(v) => v.trim().parse().map(Some).map_err(|_| {
                Error::message(format!(
                    "{name} is {v:?}, not a whole number (a job array's task index)"
                ))
            }),
        }
    };
    if let Some(text) = shard {
        if shards.is_some() {
            return Err(Error::message(
                "give --shard I/N or --shards N (with the job array's index in the \
                 environment), not both",
            ));
        }
        return Ok((parse_shard(text).map_err(Error::message)?, "--shard".into()));
    }
    if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
        let count = number("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
            Error::message("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not")
        })?;
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let index = id
            .checked_sub(min)
            .filter(|d| d % step == 0)
            .map(|d| d / step)
            .filter(|&i| i < count)
            .ok_or_else(|| {
                Error::message(format!(
                    "SLURM_ARRAY_TASK_ID = {id} is not one of the {count} tasks from \
                     SLURM_ARRAY_TASK_MIN = {min} in steps of {step}"
                ))
            })?;
        if let Some(n) = shards
            && n != count
        {
            return Err(Error::message(format!(
                "--shards {n} disagrees with SLURM_ARRAY_TASK_COUNT = {count}"
            )));
        }
        let s = Shard::new(index, count).expect("index < count");
        return Ok((s, format!("SLURM_ARRAY_TASK_ID = {id}")));
    }
    if let Some(index) = number("JOB_COMPLETION_INDEX")? {
        let count = shards.ok_or_else(|| {
            Error::message(format!(
                "JOB_COMPLETION_INDEX = {index} is set (a Kubernetes Indexed Job): give \
                 --shards N, the Job's completions (or --shard I/N)"
            ))
        })?;
        let s = Shard::new(index, count).ok_or_else(|| {
            Error::message(format!(
                "JOB_COMPLETION_INDEX = {index} is not below --shards {count}"
            ))
        })?;
        return Ok((s, format!("JOB_COMPLETION_INDEX = {index}")));
    }
    if let Some(n) = shards {
        return Err(Error::message(format!(
            "--shards {n} takes the shard's index from JOB_COMPLETION_INDEX or \
             SLURM_ARRAY_TASK_ID, and neither is set: give --shard I/{n}"
        )));
    }
    Ok((Shard::ALL, String::new()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let vars: Vec<(String, String)> = vars
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        move |k| vars.iter().find(|v| v.0 == k).map(|v| v.1.clone())
    }

    #[test]
    fn the_shard_comes_from_the_flag_or_the_job_array() {
        let none = with(&[]);
        let s = |i, n| Shard::new(i, n).unwrap();
        assert_eq!(resolve(None, None, &none).unwrap().0, Shard::ALL);
        assert_eq!(resolve(Some("2/5"), None, &none).unwrap().0, s(2, 5));
        for bad in ["5/5", "1", "a/b", "-1/3", "1/0"] {
            assert!(resolve(Some(bad), None, &none).is_err(), "{bad}");
        }
        let slurm = with(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ]);
        assert_eq!(resolve(None, None, &slurm).unwrap().0, s(3, 8));
        assert_eq!(resolve(None, Some(8), &slurm).unwrap().0, s(3, 8));
        assert!(resolve(None, Some(4), &slurm).is_err());
        // The flag wins over the environment.
        assert_eq!(resolve(Some("0/2"), None, &slurm).unwrap().0, s(0, 2));
        // --array=1-8 and --array=0-14:2.
        let from1 = with(&[
            ("SLURM_ARRAY_TASK_ID", "8"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]);
        assert_eq!(resolve(None, None, &from1).unwrap().0, s(7, 8));
        let stepped = with(&[
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ]);
        assert_eq!(resolve(None, None, &stepped).unwrap().0, s(7, 8));
        let odd = with(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ]);
        assert!(resolve(None, None, &odd).is_err());
        let k8s = with(&[("JOB_COMPLETION_INDEX", "4")]);
        assert_eq!(resolve(None, Some(6), &k8s).unwrap().0, s(4, 6));
        let e = resolve(None, None, &k8s).unwrap_err().to_string();
        assert!(e.contains("--shards"), "{e}");
        assert!(resolve(None, Some(4), &k8s).is_err());
        assert!(resolve(None, Some(4), &none).is_err());
        assert!(resolve(Some("1/4"), Some(4), &none).is_err());
        assert!(resolve(None, None, &with(&[("JOB_COMPLETION_INDEX", "x")])).is_err());
    }
}
