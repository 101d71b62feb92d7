//! `chauffeur states FILE`: the reachable state graph.

use crate::generate::load;
use crate::output::{self, Failure};
use chauffeur_grammar::explore::explore;
use chauffeur_grammar::generator::Config;
use std::path::Path;
use std::process::ExitCode;

pub fn run(path: &Path, max: usize, dot: bool, config: Config) -> Result<ExitCode, Failure> {
    let grammar = load(path)?;
    let graph = explore(&grammar, &config, max).map_err(|e| Failure::Message(e.to_string()))?;
    let mut summary = format!(
        "states: {}\ntransitions: {}\nmode: {}",
        graph.n_states(),
        graph.edges().len(),
        config.mode.as_str()
    );
    if graph.memory_bound_hit() {
        summary.push_str(&format!(
            "\nstopped at the memory bound of {} MiB: the graph is not complete (raise --max-memory-mib)",
            config.cache_limit_bytes >> 20
        ));
    } else if graph.truncated() {
        summary.push_str(&format!(
            "\nstopped at the bound of {max} states: the graph is not complete (raise --max)"
        ));
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if dot {
        eprintln!("{summary}");
        output::line(&mut out, graph.to_dot().trim_end())?;
    } else {
        output::line(&mut out, &summary)?;
    }
    Ok(ExitCode::SUCCESS)
}
