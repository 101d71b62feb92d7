//! Robustness sweeps end to end on the kinematic plant: a sweep killed (SIGKILL, in a child
//! process) and rerun gives the uninterrupted sweep's rows; shards merged give the unsharded
//! sweep's file byte for byte; the batch engines' scripts shard the grid into a partition; bad
//! sweep files are refused at their place; runs that time out or cannot start are rows.

use chauffeur_diagnostics::SourceFile;
use chauffeur_harness::sweep::PlainSweepLines;
use chauffeur_harness::sweep::{column, summary_fields, CAR_SUMMARY_COLUMNS, SUMMARY_COLUMNS};
use chauffeur_harness::sweep::{grid_len, Shard};
use chauffeur_harness::sweep::{load_sweep, merge, parse_sweep, report, run_sweep, SweepOptions};
use chauffeur_harness::sweep::{MANIFEST, RUNS};
use chauffeur_harness::{load_scenario, run, RunOptions};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chauffeur-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A sweep file in `dir` over the bundled files (absolute paths): 2 scenarios × 2 policies ×
/// (calm + the pothole at 3 scales) × `seeds` seeds.
fn write_sweep(dir: &Path, seeds: u64) -> PathBuf {
    let s = root().join("scenarios");
    // The bundled heave sweep, calm after its 20 s, to last as long as the scenarios may run.
    let heave = std::fs::read_to_string(s.join("disturbances/heave_sweep.toml"))
        .expect("the heave sweep")
        .replacen("duration_s = 20.0", "duration_s = 600.0", 1);
    assert!(heave.contains("duration_s = 600.0"));
    let heave_path = dir.join("heave_sweep.toml");
    std::fs::write(&heave_path, heave).expect("the disturbance");
    let text = format!(
        "scenarios = [{:?}, {:?}]\npolicies = [\"first\", \"random\"]\ndisturbances = [\"none\", {:?}]\namplitude_scale = [0.5, 1.0, 2.0]\nseeds = {{ from = 1, count = {seeds} }}\n",
        s.join("runs/start_off.toml"),
        s.join("runs/parking.toml"),
        heave_path,
    );
    let path = dir.join("sweep.toml");
    std::fs::write(&path, text).expect("the sweep file");
    path
}

fn sweep_into(sweep: &Path, out: &Path, shard: Shard, jobs: usize) {
    let loaded = load_sweep(sweep).expect("the sweep loads");
    let options = SweepOptions {
        jobs,
        shard,
        out: out.to_path_buf(),
    };
    run_sweep(&loaded, &options, &mut PlainSweepLines(|_: &str| {})).expect("the sweep runs");
}

fn rows_of(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join(RUNS))
        .expect("runs.csv")
        .lines()
        .map(str::to_string)
        .collect()
}

/// The child of `a_killed_sweep_rerun_gives_the_uninterrupted_rows`: runs the sweep named by
/// the environment, one job at a time, until it is killed. Not a test by itself.
#[test]
#[ignore = "run as a child process by the kill test"]
fn child_sweep_until_killed() {
    if let (Some(sweep), Some(out)) = (
        std::env::var_os("CHAUFFEUR_SWEEP_CHILD_FILE"),
        std::env::var_os("CHAUFFEUR_SWEEP_CHILD_OUT"),
    ) {
        sweep_into(Path::new(&sweep), Path::new(&out), Shard::WHOLE, 1);
    }
}

#[test]
fn a_killed_sweep_rerun_gives_the_uninterrupted_rows() {
    let dir = scratch("kill");
    let sweep = write_sweep(&dir, 4);
    let total = grid_len(&load_sweep(&sweep).expect("loads"));
    assert_eq!(total, 2 * 2 * (1 + 3) * 4);
    let killed = dir.join("killed");
    let mut child = Command::new(std::env::current_exe().expect("this test's binary"))
        .args([
            "--ignored",
            "--exact",
            "sweep::child_sweep_until_killed",
            "--nocapture",
        ])
        .env("CHAUFFEUR_SWEEP_CHILD_FILE", &sweep)
        .env("CHAUFFEUR_SWEEP_CHILD_OUT", &killed)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("the child starts");
    // Kill it (SIGKILL: no clean-up) once a few rows are in.
    let started = Instant::now();
    loop {
        let rows = std::fs::read_to_string(killed.join(RUNS))
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows > 4 {
            break;
        }
        assert!(
            child.try_wait().expect("the child's status").is_none(),
            "the child ended before it was killed"
        );
        assert!(started.elapsed() < Duration::from_secs(300), "no rows came");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("the kill");
    let status = child.wait().expect("the child's end");
    assert!(!status.success(), "killed, not finished: {status}");
    let left = rows_of(&killed).len() - 1;
    assert!(
        left > 0 && left < total,
        "{left} of {total} rows when killed"
    );
    // A record cut short, as a kill mid-write leaves it: cut off and run again.
    let mut file = std::fs::OpenOptions::new()
        .append(true)
        .open(killed.join(RUNS))
        .expect("runs.csv");
    std::io::Write::write_all(&mut file, b"77,/cut/short.toml,fir").expect("append");
    drop(file);
    sweep_into(&sweep, &killed, Shard::WHOLE, 2);
    let whole = dir.join("whole");
    sweep_into(&sweep, &whole, Shard::WHOLE, 2);
    let (resumed, uninterrupted) = (rows_of(&killed), rows_of(&whole));
    assert_eq!(uninterrupted.len(), total + 1, "a header and a row per run");
    assert_eq!(resumed, uninterrupted);
    // Rerunning a finished sweep runs nothing and changes nothing.
    sweep_into(&sweep, &whole, Shard::WHOLE, 2);
    assert_eq!(rows_of(&whole), uninterrupted);
    // A row edited by hand is not taken for the run its index names.
    let mut edited = uninterrupted.clone();
    edited[1] = edited[1].replacen(",first,", ",random,", 1);
    std::fs::write(whole.join(RUNS), edited.join("\n") + "\n").expect("edited");
    let loaded = load_sweep(&sweep).expect("loads");
    let options = SweepOptions {
        jobs: 1,
        shard: Shard::WHOLE,
        out: whole.clone(),
    };
    let said = run_sweep(&loaded, &options, &mut PlainSweepLines(|_: &str| {}))
        .expect_err("refused")
        .to_string();
    assert!(
        said.contains("run 0 is [") && said.contains("in the file, but"),
        "{said}"
    );
    // Rows no run writes are refused by every reader alike, at their line and column: a run
    // resumed on them, `merge` and `report`.
    let sim_s = column("sim_s").expect("sim_s");
    let success = column("success").expect("success");
    for (at, value, said) in [
        (
            sim_s,
            "1e300",
            "run 0's `sim_s` is `1e300`, expected a finite number within ±1e12",
        ),
        (
            sim_s,
            "NaN",
            "run 0's `sim_s` is `NaN`, expected a finite number within ±1e12",
        ),
        (
            sim_s,
            "fast",
            "run 0's `sim_s` is `fast`, expected a finite number within ±1e12",
        ),
        (
            success,
            "maybe",
            "run 0's `success` is `maybe`, expected true or false",
        ),
        // A policy the sweep does not have: a row of another grid.
        (
            column("policy").expect("policy"),
            "sensor",
            "run 0 is [\"0\", ",
        ),
    ] {
        let mut fields: Vec<String> =
            chauffeur_harness::sweep::records(&format!("{}\n", uninterrupted[1]))
                .expect("a row")
                .0
                .remove(0)
                .1;
        fields[at] = value.to_string();
        let mut edited = uninterrupted.clone();
        edited[1] = fields.join(",");
        std::fs::write(whole.join(RUNS), edited.join("\n") + "\n").expect("edited");
        let expected = format!("{}:2: {said}", whole.join(RUNS).display());
        let resumed = run_sweep(&loaded, &options, &mut PlainSweepLines(|_: &str| {}))
            .expect_err("a resumed run refuses it")
            .to_string();
        assert!(resumed.starts_with(&expected), "{resumed}");
        let merged = merge(
            std::slice::from_ref(&whole),
            &dir.join(format!("merged-{value}")),
        )
        .expect_err("merge refuses it")
        .to_string();
        assert!(merged.starts_with(&expected), "{merged}");
        let reported = report(&whole, Some(&dir.join(format!("report-{value}"))))
            .expect_err("report refuses it")
            .to_string();
        assert!(reported.starts_with(&expected), "{reported}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_merged_are_the_unsharded_sweep_row_for_row() {
    let dir = scratch("shards");
    let sweep = write_sweep(&dir, 2);
    let whole = dir.join("whole");
    sweep_into(&sweep, &whole, Shard::WHOLE, 2);
    let count = 3;
    let shards: Vec<PathBuf> = (0..count)
        .map(|index| {
            let out = dir.join(format!("shard-{index}"));
            sweep_into(&sweep, &out, Shard { index, count }, 1);
            out
        })
        .collect();
    let sizes: Vec<usize> = shards.iter().map(|s| rows_of(s).len() - 1).collect();
    assert_eq!(sizes.iter().sum::<usize>(), rows_of(&whole).len() - 1);
    assert!(
        sizes
            .iter()
            .max()
            .zip(sizes.iter().min())
            .is_some_and(|(a, b)| a - b <= 1),
        "{sizes:?}"
    );
    let merged = dir.join("merged");
    let outcome = merge(&shards, &merged).expect("the shards merge");
    assert_eq!(outcome.rows, outcome.grid_runs);
    assert_eq!(
        std::fs::read(merged.join(RUNS)).expect("merged"),
        std::fs::read(whole.join(RUNS)).expect("whole"),
    );
    // A shard folder given twice is the same rows, not a conflict.
    let again = dir.join("again");
    let twice = [shards.clone(), vec![shards[0].clone()]].concat();
    merge(&twice, &again).expect("a shard twice merges");
    assert_eq!(rows_of(&again), rows_of(&whole));
    // A partial merge can be completed by running the sweep into it.
    let partial = dir.join("partial");
    let outcome = merge(&shards[..2], &partial).expect("two of three shards");
    assert!(outcome.rows < outcome.grid_runs);
    sweep_into(&sweep, &partial, Shard::WHOLE, 2);
    assert_eq!(rows_of(&partial), rows_of(&whole));
    // The report of the merged folder: one success-rate line per scenario × policy ×
    // disturbance × amplitude, every run counted.
    let written = report(&merged, None).expect("the report");
    let total: usize = written.rates.iter().map(|p| p.runs).sum();
    assert_eq!(total, outcome.grid_runs);
    assert_eq!(written.rates.len(), 2 * 2 * (1 + 3));
    for name in [
        "success_rate.csv",
        "success_rate.png",
        "boxplots.csv",
        "tracking_error.png",
        "squeeze_force.png",
        "regrabs.png",
    ] {
        let bytes = std::fs::read(merged.join("report").join(name)).expect(name);
        assert!(bytes.len() > 100, "{name}");
        if name.ends_with(".png") {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        }
    }
    // A shard's folder holding another shard's run (pasted in by hand): `report` refuses it,
    // as `merge` does.
    let mut pasted = rows_of(&shards[0]);
    pasted.push(rows_of(&shards[1])[1].clone());
    std::fs::write(shards[0].join(RUNS), pasted.join("\n") + "\n").expect("pasted");
    let said = report(&shards[0], Some(&dir.join("pasted-report")))
        .expect_err("another shard's run")
        .to_string();
    assert!(said.contains("which is not shard 0/3's"), "{said}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_refuses_outputs_of_different_sweeps_naming_the_difference() {
    let dir = scratch("different");
    let sweep = write_sweep(&dir, 1);
    let a = dir.join("a");
    sweep_into(&sweep, &a, Shard { index: 0, count: 2 }, 1);
    let other = dir.join("other.toml");
    let text = std::fs::read_to_string(&sweep)
        .expect("the sweep")
        .replace("\"first\", ", "");
    std::fs::write(&other, text).expect("another sweep");
    let b = dir.join("b");
    sweep_into(&other, &b, Shard { index: 1, count: 2 }, 1);
    let said = merge(&[a.clone(), b.clone()], &dir.join("out"))
        .expect_err("refused")
        .to_string();
    assert_eq!(
        said,
        format!(
            "refusing to merge outputs of different sweeps: `policies` differ: [\"first\",\"random\"] in {}, [\"random\"] in {}",
            a.join(MANIFEST).display(),
            b.join(MANIFEST).display()
        )
    );
    assert!(!dir.join("out").exists(), "nothing written");
    // A folder holding only another sweep's manifest is not written over either.
    let manifest_only = dir.join("manifest-only");
    std::fs::create_dir_all(&manifest_only).expect("a folder");
    std::fs::copy(b.join(MANIFEST), manifest_only.join(MANIFEST)).expect("b's manifest");
    let said = merge(std::slice::from_ref(&a), &manifest_only)
        .expect_err("refused")
        .to_string();
    assert!(said.contains("already holds a sweep.json"), "{said}");
    assert_eq!(
        std::fs::read(manifest_only.join(MANIFEST)).expect("kept"),
        std::fs::read(b.join(MANIFEST)).expect("b's")
    );
    // Nor may a folder of one sweep be resumed by another.
    let loaded = load_sweep(&other).expect("loads");
    let options = SweepOptions {
        jobs: 1,
        shard: Shard { index: 0, count: 2 },
        out: a.clone(),
    };
    let said = run_sweep(&loaded, &options, &mut PlainSweepLines(|_: &str| {}))
        .expect_err("refused")
        .to_string();
    assert!(
        said.contains("holds the output of another sweep: `policies` differ"),
        "{said}"
    );
    // The same sweep file over a scenario whose text changed between two shards.
    let source = root().join("scenarios/runs/start_off.toml");
    let base = source.parent().expect("runs").display().to_string();
    let original = std::fs::read_to_string(&source)
        .expect("start_off")
        .replace("\"../", &format!("\"{base}/../"));
    let copy = dir.join("start_off.toml");
    std::fs::write(&copy, &original).expect("a copy");
    let sweep = dir.join("changing.toml");
    std::fs::write(
        &sweep,
        format!("scenarios = [{copy:?}]\npolicies = [\"first\"]\nseeds = [1, 2]\n"),
    )
    .expect("a sweep");
    let first = dir.join("c0");
    sweep_into(&sweep, &first, Shard { index: 0, count: 2 }, 1);
    std::fs::write(&copy, format!("# edited\n{original}")).expect("edited");
    let second = dir.join("c1");
    sweep_into(&sweep, &second, Shard { index: 1, count: 2 }, 1);
    let said = merge(&[first, second], &dir.join("c"))
        .expect_err("refused")
        .to_string();
    assert!(
        said.starts_with(
            "refusing to merge outputs of different sweeps: `scenario files' contents` differ:"
        ),
        "{said}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `script` with `sh`/`bash` and the environment `env`, a stand-in `chauffeur` on the
/// PATH printing its arguments one per line; the `--shard` argument it was given.
fn shard_argument(
    shell: &str,
    script: &str,
    env: &[(&str, String)],
    dir: &Path,
) -> Result<String, String> {
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).expect("bin");
    let stand_in = bin.join("chauffeur");
    std::fs::write(
        &stand_in,
        "#!/bin/sh\nfor a in \"$@\"; do echo \"$a\"; done\n",
    )
    .expect("stand-in");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&stand_in, std::fs::Permissions::from_mode(0o755)).expect("chmod");
    }
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let output = Command::new(shell)
        .arg("-c")
        .arg(script)
        .env("PATH", path)
        .envs(env.iter().map(|(k, v)| (*k, v.as_str())))
        .output()
        .map_err(|e| e.to_string())?;
    if !output.status.success() {
        return Err(String::from_utf8_lossy(&output.stderr).into_owned());
    }
    let args = String::from_utf8_lossy(&output.stdout).into_owned();
    let lines: Vec<&str> = args.lines().collect();
    let at = lines
        .iter()
        .position(|a| *a == "--shard")
        .ok_or(format!("no --shard in {args}"))?;
    Ok(lines
        .get(at + 1)
        .ok_or("--shard without a value")?
        .to_string())
}

fn assert_partition(shards: &[Shard], total: usize) {
    let mut owners = vec![0; total];
    for shard in shards {
        for (r, owner) in owners.iter_mut().enumerate() {
            *owner += usize::from(shard.contains(r));
        }
    }
    assert!(owners.iter().all(|&n| n == 1), "{shards:?}");
}

#[test]
fn the_batch_engines_scripts_shard_the_grid_into_a_partition() {
    let dir = scratch("deploy");
    let total = 200;
    // Slurm: every task of `--array=0-K`, with the variables Slurm sets.
    let script = std::fs::read_to_string(root().join("deploy/slurm/sweep.sbatch"))
        .expect("the sbatch script");
    let array = script
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array=0-"))
        .and_then(|k| k.trim().parse::<usize>().ok())
        .expect("an `#SBATCH --array=0-K` line");
    let slurm_env = |id: usize, min: usize, max: usize| {
        vec![
            ("SWEEP", "s.toml".to_string()),
            ("OUT", "out".to_string()),
            ("SLURM_ARRAY_TASK_ID", id.to_string()),
            ("SLURM_ARRAY_TASK_MIN", min.to_string()),
            ("SLURM_ARRAY_TASK_MAX", max.to_string()),
            ("SLURM_ARRAY_TASK_COUNT", (max - min + 1).to_string()),
        ]
    };
    let shards: Vec<Shard> = (0..=array)
        .map(|id| {
            let spec = shard_argument("bash", &script, &slurm_env(id, 0, array), &dir)
                .expect("the script runs");
            spec.parse::<Shard>().expect("a shard spec")
        })
        .collect();
    assert!(
        shards
            .iter()
            .enumerate()
            .all(|(i, s)| s.index == i && s.count == array + 1),
        "{shards:?}"
    );
    assert_partition(&shards, total);
    // An array that does not start at 0 is refused before anything runs.
    let refused =
        shard_argument("bash", &script, &slurm_env(1, 1, array), &dir).expect_err("refused");
    assert!(refused.contains("the array must be 0-(N-1)"), "{refused}");
    // Kubernetes: the Indexed Job's command for every completion index.
    let job =
        std::fs::read_to_string(root().join("deploy/kubernetes/sweep-job.yaml")).expect("the job");
    let field = |name: &str| {
        job.lines()
            .find_map(|l| {
                l.trim()
                    .strip_prefix(name)
                    .map(|v| v.trim().trim_matches('"').to_string())
            })
            .unwrap_or_default()
    };
    assert_eq!(field("completionMode:"), "Indexed");
    let completions: usize = field("completions:").parse().expect("completions");
    let lines: Vec<&str> = job.lines().collect();
    let shards_at = lines
        .iter()
        .position(|l| l.trim() == "- name: SHARDS")
        .expect("SHARDS");
    let shards_value = lines[shards_at + 1]
        .trim()
        .strip_prefix("value:")
        .map(|v| v.trim().trim_matches('"'));
    assert_eq!(
        shards_value,
        Some(completions.to_string().as_str()),
        "SHARDS = completions"
    );
    let args_at = lines
        .iter()
        .position(|l| l.trim() == "args:")
        .expect("args");
    let command = lines[args_at + 1]
        .trim()
        .strip_prefix("- ")
        .expect("one argument");
    let shards: Vec<Shard> = (0..completions)
        .map(|index| {
            let env = vec![
                ("JOB_COMPLETION_INDEX", index.to_string()),
                ("SHARDS", completions.to_string()),
                ("SWEEP", "s.toml".to_string()),
            ];
            shard_argument("sh", command, &env, &dir)
                .expect("runs")
                .parse::<Shard>()
                .expect("a shard spec")
        })
        .collect();
    assert_partition(&shards, total);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bundled sweep folder, where the relative paths of the cases resolve.
fn sweeps_dir() -> PathBuf {
    root().join("scenarios/sweeps")
}

#[test]
fn bad_sweep_files_are_refused_at_their_place_before_anything_runs() {
    let good = "scenarios = [\"../runs/start_off.toml\"]\npolicies = [\"first\"]\ndisturbances = [\"none\", \"../disturbances/road_class_c.toml\"]\namplitude_scale = [0.5, 1.0]\nseeds = { from = 1, count = 2 }\n";
    let path = sweeps_dir().join("case.toml");
    parse_sweep(&path, good).expect("the good file loads");
    // (replace, with, code, the text the error is at, words of the message)
    let cases: &[(&str, &str, &str, &str, &str)] = &[
        (
            "[\"first\"]",
            "[\"sensr\"]",
            "H053",
            "\"sensr\"",
            "`policies` holds \"sensr\", expected \"first\", \"random\" or \"sensor\"",
        ),
        (
            "[\"first\"]",
            "[\"first\", \"first\"]",
            "H054",
            "\"first\"]",
            "`policies` names the same value twice",
        ),
        (
            "[0.5, 1.0]",
            "[0.5, 0.0]",
            "H052",
            "0.0",
            "`amplitude_scale` is 0, expected a factor above 0 and at most 100",
        ),
        ("[0.5, 1.0]", "[1.5]", "H055", "1.5", "only a power of two"),
        (
            "[0.5, 1.0]",
            "[8.0]",
            "H055",
            "8.0",
            "past ISO 8608's A to E",
        ),
        (
            "count = 2",
            "count = 0",
            "H052",
            "{ from = 1, count = 0 }",
            "`seeds.count` is 0, expected a whole number from 1 to 100000",
        ),
        (
            "{ from = 1, count = 2 }",
            "[1, -2]",
            "H052",
            "[1, -2]",
            "`seeds` is -2",
        ),
        (
            "policies",
            "polices",
            "H051",
            "polices",
            "unknown field `polices`",
        ),
        (
            "[\"../runs/start_off.toml\"]",
            "[]",
            "H051",
            "[]",
            "`scenarios` is empty",
        ),
        (
            "../runs/start_off.toml",
            "../runs/missing.toml",
            "H050",
            "\"../runs/missing.toml\"",
            "cannot read the scenario file",
        ),
        (
            "../disturbances/road_class_c.toml",
            "../disturbances/cornering.toml",
            "H056",
            "\"../disturbances/cornering.toml\"",
            "the disturbance lasts 10 s (its `duration_s`), less than the scenario's `stop_after_s` (600 s) of the sweep's longest scenario",
        ),
        (
            "seeds = ",
            "plant = \"rapier\"\nseeds = ",
            "H053",
            "\"rapier\"",
            "`plant` holds \"rapier\", expected \"kinematic\" or \"physics\"",
        ),
    ];
    for &(from, to, code, at, words) in cases {
        assert!(good.contains(from), "{from}");
        let text = good.replacen(from, to, 1);
        let errors = parse_sweep(&path, &text).expect_err(&text);
        let (file, diagnostic) = errors.last().expect("an error");
        assert_eq!(file.path(), path.display().to_string(), "{text}");
        assert_eq!(
            diagnostic.code().as_str(),
            code,
            "{text}: {}",
            diagnostic.message()
        );
        assert!(
            diagnostic.message().contains(words),
            "{text}: {}",
            diagnostic.message()
        );
        let offset = text.find(at).expect("where");
        assert_eq!(
            diagnostic.span().range().start,
            offset,
            "{text}: {}",
            diagnostic.message()
        );
    }
    // A grid past the cap: 3 policies × (1 + 4) × 100000 seeds = 1.5 million runs.
    let text = good
        .replacen("[\"first\"]", "[\"first\", \"random\", \"sensor\"]", 1)
        .replacen("[0.5, 1.0]", "[0.25, 0.5, 1.0, 2.0]", 1)
        .replacen("count = 2", "count = 100000", 1);
    let errors = parse_sweep(&path, &text).expect_err("too many runs");
    assert_eq!(errors[0].1.code().as_str(), "H052");
    assert_eq!(
        errors[0].1.message(),
        "the grid holds 1500000 runs, expected at most 1000000"
    );
    // The header names the file, line and column.
    let text = good.replacen("[\"first\"]", "[\"sensr\"]", 1);
    let errors = parse_sweep(&path, &text).expect_err("refused");
    let (file, diagnostic) = &errors[0];
    assert_eq!(
        diagnostic.header(file),
        format!("{}:2:13: error: `policies` holds \"sensr\", expected \"first\", \"random\" or \"sensor\" [H053]", path.display())
    );
    // A scale that puts a disturbance out of its range: the reader's error in the scaled
    // text, then the sweep's at the scale.
    let text =
        good.replacen("road_class_c", "heave_sweep", 1)
            .replacen("[0.5, 1.0]", "[0.5, 64.0]", 1);
    let errors = parse_sweep(&path, &text).expect_err("out of range");
    assert_eq!(errors.len(), 2);
    assert_eq!(errors[0].1.code().as_str(), "P011");
    assert!(
        errors[0].1.message().contains("`sweep.amplitude` is 0.32"),
        "{}",
        errors[0].1.message()
    );
    assert!(errors[0].0.path().ends_with("heave_sweep.toml"));
    assert_eq!(errors[1].1.code().as_str(), "H055");
    assert_eq!(
        errors[1].1.span().range().start,
        text.find("64.0").expect("the scale")
    );
    // A bad scenario is its own file's error.
    let dir = scratch("bad-scenario");
    let scenario = dir.join("bad.toml");
    std::fs::write(&scenario, "seed = \"one\"\n").expect("a bad scenario");
    let text = good.replacen("../runs/start_off.toml", &scenario.display().to_string(), 1);
    let errors = parse_sweep(&path, &text).expect_err("a bad scenario");
    assert_eq!(errors[0].0.path(), scenario.display().to_string());
    assert!(
        errors[0].1.code().as_str().starts_with("H00"),
        "{}",
        errors[0].1.code().as_str()
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = SourceFile::new("", "");
}

#[test]
fn runs_that_time_out_or_cannot_start_are_rows_and_the_sweep_goes_on() {
    let dir = scratch("faults");
    let source = root().join("scenarios/runs/start_off.toml");
    let base = source.parent().expect("runs");
    // A copy whose paths are absolute and whose time limit is too short: a timeout.
    let text = std::fs::read_to_string(&source)
        .expect("start_off")
        .replace("\"../", &format!("\"{}/../", base.display()));
    // The default time limit (600 s) made short.
    let text = format!("stop_after_s = 5.0\n{text}");
    assert!(text.contains("stop_after_s = 5.0"), "{text}");
    let short = dir.join("short.toml");
    std::fs::write(&short, &text).expect("a short scenario");
    let doomed = dir.join("doomed.toml");
    std::fs::write(
        &doomed,
        std::fs::read_to_string(&source)
            .expect("start_off")
            .replace("\"../", &format!("\"{}/../", base.display())),
    )
    .expect("a scenario");
    let sweep = dir.join("sweep.toml");
    std::fs::write(
        &sweep,
        format!("scenarios = [{short:?}, {doomed:?}]\npolicies = [\"first\"]\nseeds = [1]\n"),
    )
    .expect("sweep");
    let loaded = load_sweep(&sweep).expect("loads");
    // Broken after the sweep was loaded: its run cannot start.
    std::fs::write(&doomed, "not = \"a scenario\"\n").expect("broken");
    let out = dir.join("out");
    let options = SweepOptions {
        jobs: 2,
        shard: Shard::WHOLE,
        out: out.clone(),
    };
    let outcome =
        run_sweep(&loaded, &options, &mut PlainSweepLines(|_: &str| {})).expect("the sweep runs");
    assert_eq!((outcome.ran, outcome.succeeded), (2, 0));
    let rows = rows_of(&out);
    let field = |row: &str, name: &str| {
        let (records, _) = chauffeur_harness::sweep::records(&format!("{row}\n")).expect("a row");
        records[0].1[column(name).expect(name)].clone()
    };
    assert_eq!(field(&rows[1], "end"), "timeout", "{}", rows[1]);
    assert_eq!(field(&rows[1], "success"), "false");
    assert_eq!(field(&rows[1], "sim_s"), "5");
    assert_eq!(field(&rows[2], "end"), "error", "{}", rows[2]);
    assert!(
        field(&rows[2], "fault").contains("doomed.toml:1:1: error:"),
        "{}",
        rows[2]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shard_specs_that_are_not_a_share_are_usage_errors() {
    for (spec, said) in [
        (
            "3/2",
            "shard `3/2`: INDEX is 3, expected 0 to 1 (shards are numbered from 0)",
        ),
        ("0/0", "shard `0/0`: COUNT is 0, expected 1 to 1000000"),
        ("1", "`1` is not a shard: expected INDEX/COUNT"),
        ("a/2", "`a/2` is not a shard: expected INDEX/COUNT"),
    ] {
        let error = spec.parse::<Shard>().expect_err(spec).to_string();
        assert!(error.starts_with(said), "{spec}: {error}");
    }
    assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
}

#[test]
fn the_rows_hold_every_summary_field() {
    let scenario = load_scenario(&root().join("scenarios/runs/start_off.toml")).expect("loads");
    let options = RunOptions {
        wall_time: false,
        ..RunOptions::default()
    };
    let outcome = run(&scenario, &options, &mut Vec::new(), &mut |_| {}).expect("runs");
    let mut names: Vec<String> = summary_fields(&outcome.summary)
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    let mut expected: Vec<String> = SUMMARY_COLUMNS
        .iter()
        .chain(["min_joint_margin_rad"].iter())
        .chain(CAR_SUMMARY_COLUMNS.iter())
        .map(|s| s.to_string())
        .collect();
    // The summary's JSON object is read back in key order; what counts is the same names.
    names.sort();
    expected.sort();
    assert_eq!(
        names, expected,
        "a Summary field is missing from runs.csv's columns"
    );
}

/// Two writers on one output folder (two sweeps, or two shards started together) would share
/// `runs.csv` and lose rows: the second is refused while the first holds the folder's lock,
/// and the folder opens again once the first is done.
#[test]
fn a_second_writer_on_an_output_folder_is_refused_while_the_first_holds_it() {
    use chauffeur_harness::sweep::{open_for_run, LOCK};
    let dir = scratch("lock");
    let sweep = load_sweep(&write_sweep(&dir, 1)).expect("the sweep loads");
    let out = dir.join("out");
    let first = open_for_run(&out, &sweep, Shard::WHOLE).expect("the folder opens");
    let refused = match open_for_run(&out, &sweep, "1/2".parse().expect("a shard")) {
        Ok(_) => panic!("a second writer was let in"),
        Err(e) => e.to_string(),
    };
    assert_eq!(
        refused,
        format!(
            "another sweep is writing into {} (it holds {}); wait for it to end, or give this one another --out",
            out.display(),
            out.join(LOCK).display()
        )
    );
    // Nothing of the first's was touched by the refusal.
    assert_eq!(rows_of(&out).len(), 1, "the header only");
    drop(first);
    assert!(open_for_run(&out, &sweep, Shard::WHOLE).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep is named by every file its scenarios read, not by the scenario files alone: an
/// edited grammar, cockpit or stream is another sweep (a resumed or merged sweep would
/// otherwise mix rows of two).
#[test]
fn a_scenarios_identity_covers_every_file_its_loading_read() {
    use chauffeur_harness::sweep::inputs_hash;
    let scenario = load_scenario(&root().join("scenarios/runs/start_off.toml")).expect("loads");
    let names: Vec<String> = scenario
        .inputs()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for expected in [
        "start_off.toml",
        "compact_car_assisted.toml",
        "reemc.urdf",
        "cockpit.toml",
        "wheel_lever.cfg",
        "cockpit_central.cfg",
        "start_off.txt",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} not in {names:?}"
        );
    }
    let dir = scratch("identity");
    let (a, b) = (dir.join("a.cfg"), dir.join("b.cfg"));
    std::fs::write(&a, "S -> 'x'\n").unwrap();
    std::fs::write(&b, "S -> 'y'\n").unwrap();
    let scenario_bytes = b"cockpit = \"c.toml\"\n";
    let with = |files: &[&Path]| {
        let mut inputs = vec![dir.join("s.toml")];
        inputs.extend(files.iter().map(|p| p.to_path_buf()));
        inputs_hash(scenario_bytes, &inputs)
    };
    assert_eq!(with(&[&a]), with(&[&a]));
    assert_ne!(with(&[&a]), with(&[&b]), "an edited input is another sweep");
    // Lengths first: "ab" + "" is not "a" + "b".
    std::fs::write(&a, "ab").unwrap();
    std::fs::write(&b, "").unwrap();
    let first = with(&[&a, &b]);
    std::fs::write(&a, "a").unwrap();
    std::fs::write(&b, "b").unwrap();
    assert_ne!(first, with(&[&a, &b]));
    let _ = std::fs::remove_dir_all(&dir);
}
