//! `esc sweep --shard K/N` and `esc sweep merge DIR...`: one sweep split over machines.
//!
//! The run list is the same on every machine (the run index fixes a run's parameters and seed),
//! so shard K of N runs the indices `[⌊(K−1)n/N⌋, ⌊Kn/N⌋)` and appends each finished run's
//! `sweep.csv` row, global index first, to `sweep.part-K-of-N.csv` as soon as it is done, next to
//! a manifest `sweep.part-K-of-N.json` (the scenario, the columns, the number of runs). Rerun
//! the same command to resume: the rows already there are kept and only the missing runs run.
//! `merge` checks that the parts belong to one sweep and cover every run once, and writes the
//! `sweep.csv` and plots the unsharded sweep writes, byte for byte.

use super::plot as sweep_plot;
use super::record::{csv_header, parse_record, SWEEP_CSV};
use anyhow::{anyhow, bail, Context, Result};
use esc_core::Scenario;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Shard K of N (K from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// `K/N` with 1 ≤ K ≤ N.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("`{text}`: expected K/N with 1 <= K <= N, e.g. 2/3");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (index, count) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if index >= 1 && index <= count {
        Ok(Shard { index, count })
    } else {
        Err(bad())
    }
}

impl Shard {
    /// The run indices of this shard among `runs`.
    pub fn range(&self, runs: usize) -> Range<usize> {
        runs * (self.index - 1) / self.count..runs * self.index / self.count
    }

    fn stem(&self) -> String {
        format!("sweep.part-{}-of-{}", self.index, self.count)
    }
}

/// What a part must share with every other part of its sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub name: String,
    /// The base scenario as TOML.
    pub scenario: String,
    pub columns: Vec<String>,
    pub rings: bool,
    pub runs: usize,
    pub shard: usize,
    pub shards: usize,
}

impl Manifest {
    fn same_sweep(&self, other: &Manifest) -> bool {
        Manifest {
            shard: 0,
            ..self.clone()
        } == Manifest {
            shard: 0,
            ..other.clone()
        }
    }
}

/// A shard's part file, open for appending rows.
pub struct Part {
    file: std::fs::File,
    /// The run indices whose rows the file already holds.
    pub done: Vec<usize>,
}

impl Part {
    /// Opens (or resumes) the part of `manifest` in `dir`: the manifest must match the one there,
    /// and a row cut short by an interruption is dropped.
    pub fn open(dir: &Path, manifest: &Manifest) -> Result<Part> {
        let shard = Shard {
            index: manifest.shard,
            count: manifest.shards,
        };
        let manifest_path = dir.join(format!("{}.json", shard.stem()));
        let csv_path = dir.join(format!("{}.csv", shard.stem()));
        let header = csv_header(&manifest.columns);
        if manifest_path.exists() {
            let existing = read_manifest(&manifest_path)?;
            if &existing != manifest {
                bail!(
                    "{} belongs to another sweep (its scenario, columns or run count differ); \
                     use another --out or remove it",
                    manifest_path.display()
                );
            }
        } else {
            std::fs::write(&manifest_path, serde_json::to_string_pretty(manifest)?)
                .with_context(|| format!("writing {}", manifest_path.display()))?;
        }
        let text = std::fs::read_to_string(&csv_path).unwrap_or_default();
        let complete = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
        let (kept, done) = if complete.starts_with(&header) {
            let rows = &complete[header.len()..];
            let done = rows
                .lines()
                .map(|line| {
                    row_index(line).ok_or_else(|| anyhow!("{}: bad row `{line}`", csv_path.display()))
                })
                .collect::<Result<Vec<_>>>()?;
            (complete.to_string(), done)
        } else if complete.is_empty() {
            (header, Vec::new())
        } else {
            bail!(
                "{} does not start with this sweep's header; remove it",
                csv_path.display()
            );
        };
        std::fs::write(&csv_path, kept).with_context(|| format!("writing {}", csv_path.display()))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&csv_path)
            .with_context(|| format!("opening {}", csv_path.display()))?;
        Ok(Part { file, done })
    }

    /// Appends one finished run's row, flushed, so an interruption loses only runs in flight.
    pub fn append(&mut self, row: &str) -> Result<()> {
        self.file.write_all(row.as_bytes())?;
        self.file.flush()?;
        Ok(())
    }
}

fn row_index(line: &str) -> Option<usize> {
    line.split(',').next()?.parse().ok()
}

fn read_manifest(path: &Path) -> Result<Manifest> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not a sweep part manifest", path.display()))
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// Directories holding sweep.part-K-of-N.{csv,json} files (all N parts between them)
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,

    /// Where to write sweep.csv and the plots [default: the first DIR]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The manifests of the sweep parts in `dirs`, each with its CSV's path.
fn find_parts(dirs: &[PathBuf]) -> Result<Vec<(Manifest, PathBuf)>> {
    let mut parts = Vec::new();
    for dir in dirs {
        let entries = std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))?;
        for entry in entries {
            let path = entry?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            if name.starts_with("sweep.part-") && name.ends_with(".json") {
                parts.push((read_manifest(&path)?, path.with_extension("csv")));
            }
        }
    }
    Ok(parts)
}

/// Every part's rows by run index, once each part is checked to be of `first`'s sweep and
/// every run is there exactly once.
fn joined_rows(
    parts: &[(Manifest, PathBuf)],
    first: &Manifest,
    header: &str,
) -> Result<BTreeMap<usize, String>> {
    let mut rows = BTreeMap::new();
    for (manifest, csv) in parts {
        if !manifest.same_sweep(first) {
            bail!(
                "{} belongs to another sweep than shard {} of {}",
                csv.display(),
                first.shard,
                first.shards
            );
        }
        let text = std::fs::read_to_string(csv).with_context(|| format!("reading {}", csv.display()))?;
        let body = text
            .strip_prefix(header)
            .ok_or_else(|| anyhow!("{} does not start with the sweep's header", csv.display()))?;
        for line in body.lines() {
            let i = row_index(line).ok_or_else(|| anyhow!("{}: bad row `{line}`", csv.display()))?;
            if rows.insert(i, line.to_string()).is_some() {
                bail!("run {i} is in two parts");
            }
        }
    }
    if rows.len() != first.runs || rows.keys().next_back().is_some_and(|&i| i + 1 != first.runs) {
        let missing: Vec<usize> = (0..first.runs)
            .filter(|i| !rows.contains_key(i))
            .take(10)
            .collect();
        bail!(
            "{} of {} runs are in the parts (missing, first ten: {missing:?}); resume the shards that \
             hold them with the same command",
            rows.len(),
            first.runs
        );
    }
    Ok(rows)
}

/// `esc sweep merge`: joins the parts into the unsharded sweep's files.
pub fn merge(args: MergeArgs) -> Result<()> {
    let parts = find_parts(&args.dirs)?;
    let Some((first, _)) = parts.first().cloned() else {
        bail!(
            "no sweep.part-K-of-N.json in {:?}; run `esc sweep ... --shard K/N --out DIR` first",
            args.dirs
        );
    };
    let mut shards: Vec<usize> = parts.iter().map(|(m, _)| m.shard).collect();
    shards.sort_unstable();
    if shards != (1..=first.shards).collect::<Vec<_>>() {
        bail!(
            "the parts are shards {shards:?} of {}: every shard must be there once",
            first.shards
        );
    }
    let header = csv_header(&first.columns);
    let rows = joined_rows(&parts, &first, &header)?;
    let out = args.out.unwrap_or_else(|| args.dirs[0].clone());
    std::fs::create_dir_all(&out)?;
    let mut text = header;
    let mut records = Vec::new();
    let stride = sweep_plot::stride(first.runs);
    for (i, line) in &rows {
        text.push_str(line);
        text.push('\n');
        if i % stride == 0 {
            records.push(parse_record(line, first.columns.len())?);
        }
    }
    std::fs::write(out.join(SWEEP_CSV), text)?;
    let base = Scenario::from_toml(&first.scenario).map_err(|e| anyhow!("the manifest's scenario: {e}"))?;
    let plots = sweep_plot::write_all(&out, &first.name, &first.columns, &records, first.rings, &base)?;
    println!(
        "{}: merged {} parts, {} runs: wrote {}: {SWEEP_CSV}, {}",
        first.name,
        first.shards,
        first.runs,
        out.display(),
        plots.join(", ")
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_run_once() {
        for runs in [0, 1, 7, 100, 101] {
            for count in 1..=5 {
                let covered: Vec<usize> = (1..=count)
                    .flat_map(|index| Shard { index, count }.range(runs))
                    .collect();
                assert_eq!(
                    covered,
                    (0..runs).collect::<Vec<_>>(),
                    "{runs} runs, {count} shards"
                );
            }
        }
        assert_eq!(parse_shard("2/3"), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
