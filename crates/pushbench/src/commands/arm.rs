//! `pushbench arm fk --robot franka|ur5e --q Q1,...,Qn`: the flange pose of an arm's published
//! kinematics, `{"robot", "flange": [x, y, z], "rotation": [[...], [...], [...]]}` (metres,
//! the robot's base frame, joint zero of its URDF / Menagerie model).

use anyhow::{Context, bail};
use clap::{Args, Subcommand};
use pushbench_arms::Robot;
use pushbench_arms::kinematics::fk_json;

/// `pushbench arm ...`.
#[derive(Debug, Subcommand)]
pub enum ArmCommand {
    /// Forward kinematics: the flange pose at the given joint angles.
    Fk(FkArgs),
}

/// Arguments of `pushbench arm fk`.
#[derive(Debug, Args)]
pub struct FkArgs {
    /// `franka` (7 joints) or `ur5e` (6 joints).
    #[arg(long)]
    pub robot: String,
    /// Joint angles, rad, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    pub q: String,
}

/// Runs an `arm` subcommand.
pub fn run(cmd: &ArmCommand) -> anyhow::Result<()> {
    match cmd {
        ArmCommand::Fk(args) => {
            let robot = Robot::parse(&args.robot)?;
            let q = args
                .q
                .split(',')
                .map(|v| {
                    v.trim()
                        .parse::<f64>()
                        .with_context(|| format!("--q: {v:?} is not a number"))
                })
                .collect::<anyhow::Result<Vec<f64>>>()?;
            if q.len() != robot.dof() {
                bail!(
                    "--q: {} takes {} joint angles, got {}",
                    robot.name(),
                    robot.dof(),
                    q.len()
                );
            }
            if let Some(bad) = q.iter().find(|v| !v.is_finite()) {
                bail!("--q: joint angles must be finite (got {bad})");
            }
            println!("{}", fk_json(robot.model(), &q));
            Ok(())
        }
    }
}
