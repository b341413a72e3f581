//! Which share of the manifest this process renders: objects at positions
//! p with p mod N = I, from `--shard I/N`, or from the variables a Slurm
//! array job or a Kubernetes Indexed Job sets.

/// The share `index` of `count` (`index < count`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// Whether the object at manifest position `p` (from 0) is this
    /// shard's.
    pub(crate) fn takes(self, p: usize) -> bool {
        p as u64 % self.count == self.index
    }

    /// The name of its status file's part: `3-of-8`.
    pub(crate) fn name(self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

fn number(name: &str, value: &str) -> Result<u64, String> {
    value.trim().parse::<u64>().map_err(|_| format!("{name}={value:?} is not a whole number"))
}

fn checked(index: u64, count: u64, from: &str) -> Result<Shard, String> {
    if count == 0 {
        return Err(format!("{from}: the number of shards must be at least 1"));
    }
    if index >= count {
        return Err(format!("{from}: shard {index} of {count} does not exist (shards are 0..{})", count - 1));
    }
    Ok(Shard { index, count })
}

/// The shard: `--shard I/N` (`flag`) if given; else from
/// `SLURM_ARRAY_TASK_ID` with `SLURM_ARRAY_TASK_COUNT` (I = id − min, min
/// from `SLURM_ARRAY_TASK_MIN`, 0 if unset) or with
/// `SLURM_ARRAY_TASK_MIN`/`MAX` (N = max − min + 1); else from
/// `JOB_COMPLETION_INDEX` with `count` (`--shard-count`); else the whole
/// manifest. `env` reads a variable.
pub(crate) fn resolve(
    flag: Option<&str>,
    count: Option<u64>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<Shard, String> {
    if let Some(s) = flag {
        let bad = || format!("--shard {s}: give I/N, the shard I (from 0) of N");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n) = (i.trim().parse::<u64>().map_err(|_| bad())?, n.trim().parse::<u64>().map_err(|_| bad())?);
        if count.is_some_and(|c| c != n) {
            return Err(format!("--shard {s} and --shard-count {} disagree", count.unwrap_or_default()));
        }
        return checked(i, n, &format!("--shard {s}"));
    }
    if let Some(id) = env("SLURM_ARRAY_TASK_ID") {
        let id = number("SLURM_ARRAY_TASK_ID", &id)?;
        let min = env("SLURM_ARRAY_TASK_MIN").map(|v| number("SLURM_ARRAY_TASK_MIN", &v)).transpose()?;
        let max = env("SLURM_ARRAY_TASK_MAX").map(|v| number("SLURM_ARRAY_TASK_MAX", &v)).transpose()?;
        let n = match (env("SLURM_ARRAY_TASK_COUNT"), min, max) {
            (Some(c), _, _) => number("SLURM_ARRAY_TASK_COUNT", &c)?,
            (None, Some(lo), Some(hi)) if hi >= lo => hi - lo + 1,
            (None, Some(lo), Some(hi)) => {
                return Err(format!("SLURM_ARRAY_TASK_MAX={hi} is below SLURM_ARRAY_TASK_MIN={lo}"));
            }
            _ => count.ok_or(
                "SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard-count",
            )?,
        };
        let min = min.unwrap_or(0);
        let index =
            id.checked_sub(min).ok_or(format!("SLURM_ARRAY_TASK_ID={id} is below SLURM_ARRAY_TASK_MIN={min}"))?;
        return checked(index, n, &format!("SLURM_ARRAY_TASK_ID={id}"));
    }
    if let Some(i) = env("JOB_COMPLETION_INDEX") {
        let i = number("JOB_COMPLETION_INDEX", &i)?;
        let n = count.ok_or("JOB_COMPLETION_INDEX is set: give --shard-count, the Job's completions")?;
        return checked(i, n, &format!("JOB_COMPLETION_INDEX={i}"));
    }
    match count {
        Some(_) => {
            Err("--shard-count needs a shard index: --shard, SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX".into())
        }
        None => Ok(Shard { index: 0, count: 1 }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let vars: Vec<(String, String)> = vars.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |k| vars.iter().find(|(name, _)| name == k).map(|(_, v)| v.clone())
    }

    #[test]
    fn the_flag_comes_first() {
        let env = with(&[("SLURM_ARRAY_TASK_ID", "3"), ("SLURM_ARRAY_TASK_COUNT", "8")]);
        assert_eq!(resolve(Some("1/4"), None, &env), Ok(Shard { index: 1, count: 4 }));
        assert_eq!(resolve(None, None, &env), Ok(Shard { index: 3, count: 8 }));
        assert_eq!(resolve(None, None, with(&[])), Ok(Shard { index: 0, count: 1 }));
    }

    #[test]
    fn slurm_arrays_from_one_count_from_their_minimum() {
        let env = with(&[("SLURM_ARRAY_TASK_ID", "4"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_MAX", "4")]);
        assert_eq!(resolve(None, None, env), Ok(Shard { index: 3, count: 4 }));
        let env = with(&[("SLURM_ARRAY_TASK_ID", "2"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_COUNT", "4")]);
        assert_eq!(resolve(None, None, env), Ok(Shard { index: 1, count: 4 }));
    }

    #[test]
    fn kubernetes_needs_the_count() {
        let env = with(&[("JOB_COMPLETION_INDEX", "2")]);
        assert_eq!(resolve(None, Some(3), &env), Ok(Shard { index: 2, count: 3 }));
        assert!(resolve(None, None, &env).unwrap_err().contains("--shard-count"));
        assert!(resolve(None, Some(2), &env).unwrap_err().contains("does not exist"));
    }

    #[test]
    fn bad_shards_say_why() {
        let none = with(&[]);
        assert!(resolve(Some("4/4"), None, &none).unwrap_err().contains("shard 4 of 4 does not exist"));
        assert!(resolve(Some("1/0"), None, &none).unwrap_err().contains("at least 1"));
        assert!(resolve(Some("x"), None, &none).unwrap_err().contains("give I/N"));
        assert!(resolve(Some("1/4"), Some(3), &none).unwrap_err().contains("disagree"));
        assert!(resolve(None, Some(3), &none).unwrap_err().contains("needs a shard index"));
        let env = with(&[("SLURM_ARRAY_TASK_ID", "x")]);
        assert!(resolve(None, None, env).unwrap_err().contains("not a whole number"));
    }

    #[test]
    fn shards_partition_the_positions() {
        let shards: Vec<Shard> = (0..4).map(|index| Shard { index, count: 4 }).collect();
        for p in 0..50 {
            assert_eq!(shards.iter().filter(|s| s.takes(p)).count(), 1);
        }
    }
}
