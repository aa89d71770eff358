//! Normalising a lab's axes to the task-space frame (x forward, y left, z up).
//!
//! Labs put z or y up, and subjects walk along ±x or ±y. From the data: *up* is the axis
//! along which the pelvis markers sit farthest from the foot markers (pelvis above);
//! *forward* is the horizontal axis of the pelvis's front-minus-back vector (ASIS − PSIS),
//! else of the foot's toe-minus-heel vector, else of the net displacement. Both work on a
//! treadmill, where the body does not travel. The result is a signed axis permutation, so
//! the mapping is exact and reversible; it is written into the MCAP metadata.

/// A signed permutation taking source coordinates to task-space coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Axes {
    /// For each task-space axis (x, y, z): the source axis index and its sign.
    pub map: [(usize, i8); 3],
}

impl Default for Axes {
    fn default() -> Self {
        Self {
            map: [(0, 1), (1, 1), (2, 1)],
        }
    }
}

impl Axes {
    /// Applies the mapping.
    #[must_use]
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        self.map.map(|(axis, sign)| f64::from(sign) * p[axis])
    }

    /// Human-readable form, e.g. `x=-Y y=+X z=+Z`.
    #[must_use]
    pub fn describe(&self) -> String {
        let names = ['X', 'Y', 'Z'];
        let part = |ts: char, (axis, sign): (usize, i8)| {
            format!("{ts}={}{}", if sign > 0 { '+' } else { '-' }, names[axis])
        };
        format!(
            "{} {} {}",
            part('x', self.map[0]),
            part('y', self.map[1]),
            part('z', self.map[2])
        )
    }

    /// From an up axis and a forward axis (each index + sign); y = z × x.
    #[must_use]
    pub fn from_up_forward(up: (usize, i8), forward: (usize, i8)) -> Self {
        // Unit vectors in source coordinates.
        let unit = |(a, s): (usize, i8)| {
            let mut v = [0i8; 3];
            v[a] = s;
            v
        };
        let (z, x) = (unit(up), unit(forward));
        let y = [
            z[1] * x[2] - z[2] * x[1],
            z[2] * x[0] - z[0] * x[2],
            z[0] * x[1] - z[1] * x[0],
        ];
        let to_axis = |v: [i8; 3]| -> (usize, i8) {
            let a = v.iter().position(|&c| c != 0).unwrap_or(1);
            (a, v[a])
        };
        Self {
            map: [forward, to_axis(y), up],
        }
    }
}

/// Marker roles used to find the axes, by label (case-insensitive, prefix stripped).
fn role(label: &str) -> Option<Role> {
    let l = label.to_ascii_uppercase();
    let l = l.trim_start_matches(['L', 'R', '_']);
    match l {
        "ASI" | "ASIS" | "IAS" => Some(Role::Front),
        "PSI" | "PSIS" | "IPS" => Some(Role::Back),
        "SACR" | "SACRUM" => Some(Role::Back),
        "HEE" | "HEEL" | "FCC" | "CAL" => Some(Role::Heel),
        "TOE" | "MT2" | "FM2" | "MT1" | "FM1" | "MT5" | "FM5" => Some(Role::Toe),
        _ => None,
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Role {
    Front,
    Back,
    Heel,
    Toe,
}

/// Detects the axes from marker frames (any units; `None` = missing).
/// Falls back to `fallback_up` (e.g. from the C3D `POINT:Y_SCREEN`) and to +X forward.
#[must_use]
pub fn detect(
    labels: &[String],
    frames: &[Vec<Option<[f64; 3]>>],
    fallback_up: Option<(usize, i8)>,
) -> Axes {
    let roles: Vec<Option<Role>> = labels.iter().map(|l| role(l)).collect();
    // Mean position of each role over all frames, and net travel of the pelvis.
    let mut sum = [[0.0f64; 3]; 4];
    let mut n = [0usize; 4];
    for row in frames {
        for (p, r) in row.iter().zip(&roles) {
            if let (Some(p), Some(r)) = (p, r) {
                let k = *r as usize;
                for a in 0..3 {
                    sum[k][a] += p[a];
                }
                n[k] += 1;
            }
        }
    }
    let mean = |r: Role| -> Option<[f64; 3]> {
        let k = r as usize;
        (n[k] > 0).then(|| sum[k].map(|s| s / n[k] as f64))
    };
    let diff = |a: Option<[f64; 3]>, b: Option<[f64; 3]>| {
        Some([a?[0] - b?[0], a?[1] - b?[1], a?[2] - b?[2]])
    };
    let pelvis = mean(Role::Front).or(mean(Role::Back));
    let feet = mean(Role::Heel).or(mean(Role::Toe));
    let up = diff(pelvis, feet)
        .map(|d| dominant(d, &[0, 1, 2]))
        .or(fallback_up)
        .unwrap_or((2, 1));
    let horizontal: Vec<usize> = (0..3).filter(|&a| a != up.0).collect();
    let forward = diff(mean(Role::Front), mean(Role::Back))
        .or_else(|| diff(mean(Role::Toe), mean(Role::Heel)))
        .or_else(|| travel(frames))
        .map_or((horizontal[0], 1), |d| dominant(d, &horizontal));
    Axes::from_up_forward(up, forward)
}

/// The axis among `axes` with the largest |component|, with its sign.
fn dominant(d: [f64; 3], axes: &[usize]) -> (usize, i8) {
    let mut best = axes.first().copied().unwrap_or(0);
    for &a in axes {
        if d[a].abs() > d[best].abs() {
            best = a;
        }
    }
    (best, if d[best] < 0.0 { -1 } else { 1 })
}

/// Net travel of the mean of all visible markers, first frame to last.
fn travel(frames: &[Vec<Option<[f64; 3]>>]) -> Option<[f64; 3]> {
    let centroid = |row: &Vec<Option<[f64; 3]>>| {
        let pts: Vec<[f64; 3]> = row.iter().flatten().copied().collect();
        (!pts.is_empty()).then(|| {
            let k = pts.len() as f64;
            [0, 1, 2].map(|a| pts.iter().map(|p| p[a]).sum::<f64>() / k)
        })
    };
    let first = frames.iter().find_map(centroid)?;
    let last = frames.iter().rev().find_map(centroid)?;
    Some([last[0] - first[0], last[1] - first[1], last[2] - first[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_is_z_cross_x() {
        // Forward −Y, up +Z: left = Z × (−Y) = +X (worked by hand).
        let a = Axes::from_up_forward((2, 1), (1, -1));
        assert_eq!(a.map, [(1, -1), (0, 1), (2, 1)]);
        assert_eq!(a.apply([1.0, 2.0, 3.0]), [-2.0, 1.0, 3.0]);
        // Y up, X forward (OpenSim): left = Y × X = −Z.
        let b = Axes::from_up_forward((1, 1), (0, 1));
        assert_eq!(b.map, [(0, 1), (2, -1), (1, 1)]);
    }

    #[test]
    fn detects_treadmill_walker_along_minus_y() {
        let labels: Vec<String> = ["LASI", "RASI", "LPSI", "RPSI", "LHEE", "LTOE"]
            .map(String::from)
            .to_vec();
        // Pelvis at z ≈ 1, front at y = −0.1 (walking towards −Y), feet on the floor.
        let row = vec![
            Some([0.1, -0.1, 1.0]),
            Some([-0.1, -0.1, 1.0]),
            Some([0.05, 0.1, 1.0]),
            Some([-0.05, 0.1, 1.0]),
            Some([0.1, 0.1, 0.05]),
            Some([0.1, -0.1, 0.05]),
        ];
        let a = detect(&labels, &[row], None);
        assert_eq!(a.describe(), "x=-Y y=+X z=+Z");
    }
}
