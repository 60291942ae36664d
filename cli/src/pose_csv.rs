//! The pose CSV format every command reads and writes.
//!
//! A header line whose first seven columns are `x,y,z,qw,qx,qy,qz`, then one pose a line: the
//! position of the gripper frame in the object frame in metres and its orientation as a unit
//! quaternion `w, x, y, z` (a norm within 1e-6 of 1 is renormalised; `q` and `−q` are the same
//! rotation). More columns may follow the seven (quality, status, ...): they are kept by the
//! writer and ignored by the reader, so every pose file graspmc writes can be read back. Empty
//! lines and lines starting with `#` are skipped. Every row must have as many fields as the
//! header; a bad row is reported by its line number.

use std::path::Path;

use graspmc::pose::Pose;

use crate::csv::split_line;
use crate::error::{CliError, CliResult};

/// The first seven columns of a pose CSV.
pub const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

/// The poses of the pose CSV file at `path`.
pub fn read_poses(path: &Path) -> CliResult<Vec<Pose>> {
    let text = std::fs::read_to_string(path)
        .map_err(|error| CliError::failure(format!("cannot read {}: {error}", path.display())))?;
    parse_poses(&text).map_err(|reason| CliError::failure(format!("{}: {reason}", path.display())))
}

/// The poses of a pose CSV text; `Err` says which line is wrong and how.
pub fn parse_poses(text: &str) -> Result<Vec<Pose>, String> {
    let mut columns = None;
    let mut poses = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let at = |reason: String| format!("line {number}: {reason}");
        let fields = split_line(line).map_err(at)?;
        let Some(expected) = columns else {
            let names: Vec<&str> = fields.iter().map(|f| f.trim()).collect();
            if names.len() < POSE_COLUMNS.len() || names[..POSE_COLUMNS.len()] != POSE_COLUMNS {
                return Err(at(format!(
                    "the header must start with the columns {}, found `{line}`",
                    POSE_COLUMNS.join(",")
                )));
            }
            columns = Some(fields.len());
            continue;
        };
        if fields.len() != expected {
            return Err(at(format!("{} fields, the header has {expected}", fields.len())));
        }
        let mut values = [0.0; 7];
        for (value, (field, name)) in values.iter_mut().zip(fields.iter().zip(POSE_COLUMNS)) {
            *value = field
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| at(format!("column {name}: `{field}` is not a finite number")))?;
        }
        let pose = Pose::try_from_arrays(
            [values[0], values[1], values[2]],
            [values[3], values[4], values[5], values[6]],
        )
        .map_err(|error| at(error.to_string()))?;
        poses.push(pose);
    }
    if columns.is_none() {
        return Err(format!(
            "no header line (expected one starting with {})",
            POSE_COLUMNS.join(",")
        ));
    }
    Ok(poses)
}

/// The seven pose fields of `pose`, each the shortest text that reads back as the same number.
pub fn pose_fields(pose: &Pose) -> Vec<String> {
    pose.position_array()
        .iter()
        .chain(pose.orientation_wxyz().iter())
        .map(f64::to_string)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn written_poses_read_back_exactly() {
        let pose = Pose::new(
            Vector3::new(0.1, -0.02, 1.0 / 3.0),
            UnitQuaternion::from_euler_angles(0.3, -1.2, 2.0),
        );
        let text = format!(
            "# a comment\n{},quality\n\n{},0.5\n",
            POSE_COLUMNS.join(","),
            pose_fields(&pose).join(",")
        );
        assert_eq!(parse_poses(&text).unwrap(), [pose]);
    }

    #[test]
    fn bad_rows_are_reported_by_line_number() {
        let header = "x,y,z,qw,qx,qy,qz";
        let cases = [
            (
                format!("{header}\n0,0,0,1,0,0,0\n0,0,0,1,0,0\n"),
                "line 3: 6 fields",
            ),
            (
                format!("{header}\n0,0,zero,1,0,0,0\n"),
                "line 2: column z: `zero`",
            ),
            (
                format!("{header}\n0,0,0,2,0,0,0\n"),
                "line 2: orientation is not a unit quaternion",
            ),
            (format!("{header}\n0,0,0,1,0,0,NaN\n"), "line 2: column qz"),
            ("x,y,z,qx,qy,qz,qw\n".to_owned(), "line 1: the header must start"),
            ("# only a comment\n".to_owned(), "no header line"),
        ];
        for (text, expected) in cases {
            let error = parse_poses(&text).unwrap_err();
            assert!(
                error.starts_with(expected),
                "{error:?} should start with {expected:?}"
            );
        }
    }
}
