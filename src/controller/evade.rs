//! Departure D12 `evade`: out of the way of a body that moves (`docs/ALGORITHM.md`, "D12").

use crate::footprint::Circle;
use crate::safety::Mover;

/// A mover that would touch the robot within this \[s\] (both keeping their velocities) makes
/// the robot step out of its lane.
pub const EVADE_HORIZON: f64 = 2.0;
/// The robot steps this much \[m\] beyond the lane's edge.
pub const EVADE_MARGIN: f64 = 0.1;
/// A mover slower than this \[m/s\] is left to the scan and the governor.
const EVADE_MIN_SPEED: f64 = 0.1;

/// Departure D12: where to step (robot frame \[m\], a translation of the origin) so that no
/// mover walks into the robot: for the mover that would first come within `d_s` of a circle
/// of the footprint standing where it is within [`EVADE_HORIZON`] (the mover keeping its
/// velocity), the lane its disc sweeps (the disc's radius plus each circle's radius plus `d_s`
/// either side of its line) and the nearer way out of it, across the line, to
/// [`EVADE_MARGIN`] beyond the edge; `None` when no mover comes that near that soon. Ties go
/// to the side of `goal`.
pub(crate) fn evade_target(
    circles: &[Circle],
    movers: &[Mover],
    d_s: f64,
    goal: [f64; 2],
) -> Option<[f64; 2]> {
    let mut first: Option<(f64, [f64; 2])> = None;
    for m in movers {
        let w = m.velocity;
        let speed = w[0].hypot(w[1]);
        if speed < EVADE_MIN_SPEED {
            continue;
        }
        // the first contact of the mover's disc with a circle, within the horizon
        let mut t_c = f64::INFINITY;
        for c in circles {
            let p = [m.center[0] - c.center[0], m.center[1] - c.center[1]];
            let rr = c.radius + m.radius + d_s;
            let c0 = p[0] * p[0] + p[1] * p[1] - rr * rr;
            let half_b = p[0] * w[0] + p[1] * w[1];
            let t = if c0 <= 0.0 {
                0.0
            } else if half_b >= 0.0 {
                continue;
            } else {
                let a = speed * speed;
                let disc = half_b * half_b - a * c0;
                if disc < 0.0 {
                    continue;
                }
                (-half_b - disc.sqrt()) / a
            };
            t_c = t_c.min(t);
        }
        if t_c > EVADE_HORIZON || first.is_some_and(|(t, _)| t <= t_c) {
            continue;
        }
        // the lane: across the relative motion, each circle must clear the disc's line
        let n = [-w[1] / speed, w[0] / speed];
        let (mut plus, mut minus) = (0.0f64, 0.0f64);
        for c in circles {
            let s = (c.center[0] - m.center[0]) * n[0] + (c.center[1] - m.center[1]) * n[1];
            let rr = c.radius + m.radius + d_s;
            plus = plus.max(rr - s);
            minus = minus.max(rr + s);
        }
        let toward_goal = goal[0] * n[0] + goal[1] * n[1] >= 0.0;
        let side = if plus < minus || (plus == minus && toward_goal) {
            plus + EVADE_MARGIN
        } else {
            -(minus + EVADE_MARGIN)
        };
        first = Some((t_c, [side * n[0], side * n[1]]));
    }
    first.map(|(_, target)| target)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jackal() -> Vec<Circle> {
        vec![
            Circle::new([0.127, 0.0], 0.25).unwrap(),
            Circle::new([-0.127, 0.0], 0.25).unwrap(),
        ]
    }

    fn person(center: [f64; 2], velocity: [f64; 2]) -> Mover {
        Mover {
            center,
            velocity,
            radius: 0.3,
        }
    }

    #[test]
    fn a_person_walking_at_the_robot_is_left_by_the_nearer_side() {
        // 0.1 m to the left of the robot's line, 1 m/s at it: out to the right, 0.1 m beyond
        // the lane's edge (0.25 + 0.3 + d_s = 0.65 m from the person's line)
        let t = evade_target(
            &jackal(),
            &[person([2.5, 0.1], [-1.0, 0.0])],
            0.1,
            [5.0, 0.0],
        )
        .expect("a target");
        assert!(t[0].abs() < 1e-12 && (t[1] + 0.65).abs() < 1e-12, "{t:?}");
        // mirrored: to the left
        let t = evade_target(
            &jackal(),
            &[person([2.5, -0.1], [-1.0, 0.0])],
            0.1,
            [5.0, 0.0],
        )
        .unwrap();
        assert!((t[1] - 0.65).abs() < 1e-12, "{t:?}");
        // already within d_s: the same way out
        let t = evade_target(
            &jackal(),
            &[person([0.9, 0.1], [-1.0, 0.0])],
            0.1,
            [5.0, 0.0],
        )
        .unwrap();
        assert!((t[1] + 0.65).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn no_step_for_a_person_passing_wide_slow_far_or_walking_away() {
        let none = |m: Mover| evade_target(&jackal(), &[m], 0.1, [5.0, 0.0]);
        // its lane clears the robot: 1.5 m to the side
        assert_eq!(none(person([2.5, 1.5], [-1.0, 0.0])), None);
        // slower than 0.1 m/s
        assert_eq!(none(person([1.2, 0.0], [-0.05, 0.0])), None);
        // contact after the 2 s horizon (5 m away at 1 m/s)
        assert_eq!(none(person([5.8, 0.0], [-1.0, 0.0])), None);
        // walking away
        assert_eq!(none(person([1.5, 0.0], [1.0, 0.0])), None);
    }

    #[test]
    fn the_first_contact_decides_and_a_tie_goes_to_the_goals_side() {
        // a person crossing from the right reaches the robot first; one far ahead later
        let first = person([0.0, -1.2], [0.0, 1.0]);
        let later = person([3.0, 0.0], [-1.0, 0.0]);
        let t = evade_target(&jackal(), &[later, first], 0.1, [5.0, 0.0]).unwrap();
        // across the crossing person's line (x = 0): both circles must clear it, the nearer
        // way is either (symmetric footprint), and the goal is ahead (+x)
        assert!(t[1].abs() < 1e-12 && (t[0] - (0.127 + 0.65 + EVADE_MARGIN)).abs() < 1e-12);
        let back = evade_target(&jackal(), &[first], 0.1, [-5.0, 0.0]).unwrap();
        assert!(back[0] < 0.0, "{back:?}");
    }
}
