//! `chauffeur sim COCKPIT.toml`.

use crate::output::{self, Failure};
use chauffeur_grammar::generator::DEFAULT_SEED;
use chauffeur_physics::cockpit::load_cockpit;
use chauffeur_physics::cockpit::PedalKind;
use chauffeur_physics::disturbance::{load_disturbance, MAX_DURATION_S};
use chauffeur_physics::robot::{check_driver_frames, load_kinematics};
use chauffeur_physics::runs::{run_wheel_turn, WheelTurnConfig};
use chauffeur_physics::world::WorldConfig;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;

/// How the physics is set up (the options that trade accuracy for speed).
pub struct Physics {
    pub solver_iterations: usize,
    pub lock_torso: bool,
    /// `PEDAL=TRAVEL` holds, as given.
    pub pedals: Vec<String>,
}

/// Reads a `--pedal PEDAL=TRAVEL` argument.
fn parse_pedal(arg: &str) -> Result<(PedalKind, f64), Failure> {
    let (name, travel) = arg.split_once('=').ok_or_else(|| {
        Failure::Message(format!(
            "--pedal {arg}: expected PEDAL=TRAVEL, e.g. --pedal brake=0.5"
        ))
    })?;
    let name = name.trim();
    let kind = PedalKind::ALL
        .into_iter()
        .find(|kind| kind.name() == name)
        .ok_or_else(|| {
            Failure::Message(format!(
                "--pedal {arg}: unknown pedal `{name}`, expected accelerator, brake or clutch"
            ))
        })?;
    match travel.trim().parse::<f64>() {
        Ok(t) if (0.0..=1.0).contains(&t) => Ok((kind, t)),
        _ => Err(Failure::Message(format!(
            "--pedal {arg}: the travel must be a fraction of full travel from 0 to 1, found `{travel}`"
        ))),
    }
}

pub fn run(
    cockpit_path: &Path,
    seconds: f64,
    disturbance: Option<&Path>,
    seed: Option<u64>,
    physics: Physics,
) -> Result<ExitCode, Failure> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_DURATION_S) {
        return Err(Failure::Message(format!(
            "--seconds must be a positive number of seconds up to {MAX_DURATION_S}, found {}",
            if seconds.abs() >= 1e6 {
                format!("{seconds:e}")
            } else {
                format!("{seconds}")
            }
        )));
    }
    let pedals = physics
        .pedals
        .iter()
        .map(|arg| parse_pedal(arg))
        .collect::<Result<Vec<_>, _>>()?;
    let cockpit = load_cockpit(cockpit_path).map_err(|e| Failure::Diagnostic(e.render()))?;
    let urdf = cockpit.robot_urdf.clone().ok_or_else(|| {
        Failure::Message(format!(
            "{} names no robot; consider adding `robot = \"../robot/reemc.urdf\"`",
            cockpit_path.display()
        ))
    })?;
    let (robot, kinematics) =
        load_kinematics(&urdf).map_err(|e| Failure::Diagnostic(e.render()))?;
    check_driver_frames(&urdf, &kinematics).map_err(|e| Failure::Message(e.to_string()))?;
    let disturbance = match disturbance {
        Some(path) => {
            let seed = seed.unwrap_or_else(|| {
                output::note(&format!("chauffeur: disturbance with the default seed {DEFAULT_SEED} (choose one with --seed N)"));
                DEFAULT_SEED
            });
            let disturbance =
                load_disturbance(path, seed, 0.001).map_err(|e| Failure::Diagnostic(e.render()))?;
            // Past its end a disturbance holds its last sample, which the body would feel as a
            // sudden stop: a run may not outlast it.
            if seconds > disturbance.duration_s() + 1e-9 {
                return Err(Failure::Message(format!(
                    "--seconds {seconds} is longer than {} lasts (duration_s = {}); consider --seconds {} or a longer duration_s",
                    path.display(),
                    disturbance.duration_s(),
                    disturbance.duration_s()
                )));
            }
            Some(disturbance)
        }
        None if seed.is_some() => {
            return Err(Failure::Message(
                "--seed only seeds a disturbance; consider adding --disturbance FILE".into(),
            ))
        }
        None => None,
    };
    let config = WheelTurnConfig {
        seconds,
        pedals,
        world: WorldConfig {
            disturbance,
            solver_iterations: physics.solver_iterations,
            lock_torso: physics.lock_torso,
            ..WorldConfig::default()
        },
        ..WheelTurnConfig::default()
    };
    // Progress redrawn in place only on a terminal: in a log, `\r` lines run together.
    let show_progress = seconds > 3.0 && std::io::stderr().is_terminal();
    let summary = run_wheel_turn(&cockpit, &robot, &kinematics, &config, |t| {
        if show_progress {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\rchauffeur: sim: {t:.0} / {seconds:.0} s");
            let _ = err.flush();
        }
    })
    .map_err(|e| Failure::Message(e.to_string()))?;
    if show_progress {
        output::note("");
    }
    for slip in &summary.grasp_slips {
        output::note(&format!(
            "chauffeur: sim: the {} hand slipped at {:.3} s under {:.1} N",
            slip.side, slip.time_s, slip.force_n
        ));
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    // Pedal holds only when asked for, so the default line keeps its documented keys.
    let pedals = if summary.pedals.is_empty() {
        String::new()
    } else {
        let holds: Vec<String> = summary
            .pedals
            .iter()
            .map(|h| {
                format!(
                    "{{\"pedal\":\"{}\",\"commanded\":{},\"mean_travel\":{:.4},\"max_travel_error\":{:.4},\"max_contact_force_n\":{:.2}}}",
                    h.pedal.name(),
                    h.commanded,
                    h.mean_travel,
                    h.max_travel_error,
                    h.max_contact_force_n
                )
            })
            .collect();
        format!(",\"pedals\":[{}]", holds.join(","))
    };
    output::line(
        &mut out,
        &format!(
            "{{\"steps\":{},\"wall_s\":{:.3},\"us_per_step\":{:.1},\"wheel_rms_error_deg\":{:.4},\"wheel_max_error_deg\":{:.4},\"max_squeeze_force_n\":{:.3},\"grasp_slips\":{},\"max_ik_residual_m\":{:.2e}{pedals}}}",
            summary.steps,
            summary.wall_s,
            summary.us_per_step,
            summary.wheel_rms_error_deg,
            summary.wheel_max_error_deg,
            summary.max_squeeze_force_n,
            summary.grasp_slips.len(),
            summary.max_ik_residual_m
        ),
    )?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(seconds: f64, disturbance: Option<&str>) -> String {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let disturbance = disturbance.map(|d| root.join("scenarios/disturbances").join(d));
        let physics = Physics {
            solver_iterations: 2,
            lock_torso: true,
            pedals: Vec::new(),
        };
        match run(
            &root.join("scenarios/cockpit/compact_car.toml"),
            seconds,
            disturbance.as_deref(),
            Some(1),
            physics,
        ) {
            Err(Failure::Message(message)) => message.replace(&format!("{}/", root.display()), ""),
            _ => panic!("--seconds {seconds} must be refused"),
        }
    }

    #[test]
    fn seconds_are_checked_against_the_cap_and_the_disturbance() {
        for (seconds, shown) in [
            (f64::NAN, "NaN"),
            (1e300, "1e300"),
            (3601.0, "3601"),
            (0.0, "0"),
        ] {
            assert_eq!(
                refused(seconds, None),
                format!("--seconds must be a positive number of seconds up to 3600, found {shown}")
            );
        }
        assert_eq!(
            refused(9.0, Some("pothole.toml")),
            "--seconds 9 is longer than scenarios/disturbances/pothole.toml lasts (duration_s = 8); consider --seconds 8 or a longer duration_s"
        );
    }
}
