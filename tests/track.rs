//! The tracker on simulated scans (`fuzzyavoid::track`; `docs/ALGORITHM.md`, "Tracking"):
//! people walking past a still or moving robot, with range noise; still posts and walls.

#[path = "common/grids.rs"]
mod grids;

use fuzzyavoid::sim::{Lidar, LidarConfig, Obstacle, ObstacleShape, World};
use fuzzyavoid::track::{Track, Tracker, TrackerConfig};
use grids::{new_lidar, scan_of};

fn noisy_lidar(seed: u64) -> Lidar {
    Lidar::new(LidarConfig {
        noise_std: 0.01,
        seed,
        ..LidarConfig::default()
    })
    .unwrap()
}

fn wall(a: [f64; 2], b: [f64; 2]) -> Obstacle {
    Obstacle::new("wall", ObstacleShape::Segment { a, b }).unwrap()
}

fn post(center: [f64; 2], radius: f64) -> Obstacle {
    Obstacle::new("post", ObstacleShape::Circle { center, radius }).unwrap()
}

/// The robot's pose at `t`: from `start`, at `velocity` (world frame) without turning.
fn pose_at(start: [f64; 3], velocity: [f64; 2], t: f64) -> [f64; 3] {
    [
        start[0] + velocity[0] * t,
        start[1] + velocity[1] * t,
        start[2],
    ]
}

/// The confirmed track nearest `p`, if any within 0.5 m.
fn track_near(tracks: &[Track], p: [f64; 2]) -> Option<Track> {
    tracks
        .iter()
        .filter(|t| t.confirmed)
        .map(|t| ((t.position[0] - p[0]).hypot(t.position[1] - p[1]), t))
        .filter(|(d, _)| *d < 0.5)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, t)| *t)
}

#[test]
fn people_walking_by_are_tracked_to_a_tenth_of_a_metre_per_second_after_one_second() {
    // a person (r 0.25 m) crossing, approaching, receding or walking diagonally at 0.5, 1.0 and
    // 1.5 m/s, seen at 10 Hz with 0.01 m range noise by a robot standing still or driving at
    // 0.5 m/s; the velocity error of the person's track from 1 s after it was born
    let dt = 0.1;
    let mut sq = 0.0;
    let mut samples = 0usize;
    let mut switches = 0usize;
    let mut runs = 0usize;
    let cases: [([f64; 2], [f64; 2]); 4] = [
        ([1.5, -2.5], [0.0, 1.0]),     // crossing right to left
        ([3.5, 0.3], [-1.0, 0.0]),     // coming toward the robot
        ([0.8, 0.4], [1.0, 0.0]),      // walking away ahead of it
        ([0.5, 2.5], [0.707, -0.707]), // diagonally across
    ];
    for (k, (p0, dir)) in cases.into_iter().enumerate() {
        for speed in [0.5, 1.0, 1.5] {
            for robot_v in [[0.0, 0.0], [0.5, 0.0]] {
                let seed = (k * 10 + (speed * 2.0) as usize) as u64;
                let v = [dir[0] * speed, dir[1] * speed];
                let world =
                    World::new(vec![Obstacle::moving("person", p0, 0.25, v).unwrap()]).unwrap();
                let mut lidar = noisy_lidar(seed);
                let mut tracker = Tracker::new(TrackerConfig::default()).unwrap();
                let start = [0.0, 0.0, 0.3];
                let mut id = None;
                let steps = (2.5 / speed / dt).round().max(25.0) as usize;
                for s in 0..steps.min(40) {
                    let t = s as f64 * dt;
                    let pose = pose_at(start, robot_v, t);
                    let ranges = lidar.scan(&world, pose, t).to_vec();
                    let tracks = tracker.update(&scan_of(&lidar, &ranges), pose, t).unwrap();
                    let truth = [p0[0] + v[0] * t, p0[1] + v[1] * t];
                    if (truth[0] - pose[0]).hypot(truth[1] - pose[1]) < 0.8 {
                        break; // the person would walk into the robot
                    }
                    let Some(tr) = track_near(tracks, truth) else {
                        continue;
                    };
                    if id.is_some_and(|i| i != tr.id) {
                        switches += 1;
                    }
                    id = Some(tr.id);
                    if t - tr.born >= 1.0 - 1e-9 {
                        sq += (tr.velocity[0] - v[0]).powi(2) + (tr.velocity[1] - v[1]).powi(2);
                        samples += 1;
                        assert!(
                            tr.moving,
                            "a person at {speed} m/s, case {k}, t {t}: {tr:?}"
                        );
                    }
                }
                runs += 1;
            }
        }
    }
    let rms = (sq / samples as f64).sqrt();
    eprintln!("{runs} runs, {samples} samples after 1 s, velocity RMS error {rms:.3} m/s, {switches} id switches");
    assert!(samples > 200, "{samples} samples");
    assert!(rms <= 0.1, "velocity RMS error {rms} m/s");
    assert_eq!(switches, 0);
}

#[test]
fn still_posts_are_static_tracks_and_walls_are_not_tracked() {
    // a corridor 3 m wide with two posts, driven along at 0.5 m/s for 6 s with noise
    let world = World::new(vec![
        wall([-1.0, 1.5], [8.0, 1.5]),
        wall([-1.0, -1.5], [8.0, -1.5]),
        post([2.0, 0.8], 0.1),
        post([4.0, -0.7], 0.15),
    ])
    .unwrap();
    let mut lidar = noisy_lidar(3);
    let mut tracker = Tracker::new(TrackerConfig::default()).unwrap();
    let mut moving_seen = 0;
    let mut post_tracks = [false, false];
    for s in 0..60 {
        let t = s as f64 * 0.1;
        let pose = pose_at([0.0, 0.0, 0.0], [0.5, 0.0], t);
        let ranges = lidar.scan(&world, pose, t).to_vec();
        let tracks = tracker.update(&scan_of(&lidar, &ranges), pose, t).unwrap();
        moving_seen += tracks.iter().filter(|t| t.moving).count();
        for (k, c) in [[2.0, 0.8], [4.0, -0.7]].into_iter().enumerate() {
            if let Some(tr) = track_near(tracks, c) {
                post_tracks[k] = true;
                assert!(tr.speed() < 0.3, "post {k} at {t} s: {tr:?}");
            }
        }
        // no track on a wall: every confirmed track is at a post
        for tr in tracks.iter().filter(|t| t.confirmed) {
            assert!(
                tr.position[1].abs() < 1.2,
                "a track on a wall at {t} s: {tr:?}"
            );
        }
    }
    assert_eq!(moving_seen, 0);
    assert_eq!(post_tracks, [true, true]);
}

#[test]
fn a_person_walking_past_posts_is_the_only_moving_track() {
    let world = World::new(vec![
        post([2.0, 1.0], 0.1),
        post([2.5, -1.0], 0.1),
        Obstacle::moving("person", [3.0, -2.0], 0.25, [0.0, 1.0]).unwrap(),
    ])
    .unwrap();
    let mut lidar = new_lidar(4.0);
    let mut tracker = Tracker::new(TrackerConfig::default()).unwrap();
    let mut last = Vec::new();
    for s in 0..35 {
        let t = s as f64 * 0.1;
        let ranges = lidar.scan(&world, [0.0, 0.0, 0.0], t).to_vec();
        last = tracker
            .update(&scan_of(&lidar, &ranges), [0.0, 0.0, 0.0], t)
            .unwrap()
            .to_vec();
    }
    let moving: Vec<&Track> = last.iter().filter(|t| t.moving).collect();
    assert_eq!(moving.len(), 1, "{last:?}");
    let p = moving[0];
    assert!(
        (p.position[0] - 3.0).abs() < 0.1 && (p.position[1] - 1.4).abs() < 0.15,
        "{p:?}"
    );
    assert!(
        (p.velocity[1] - 1.0).abs() < 0.15 && p.velocity[0].abs() < 0.15,
        "{p:?}"
    );
    assert!((p.radius - 0.25).abs() < 0.08, "{p:?}");
    assert_eq!(
        last.iter().filter(|t| t.confirmed && !t.moving).count(),
        2,
        "{last:?}"
    );
}

/// When (\[s\], 4 s followed at 10 Hz) the track of a person walking from `start` at `velocity`
/// first moves, seen by a robot driving at `robot_v` from the origin; a post at `post_at`
/// (r 0.1 m) never moves.
fn person_moving_from(
    start: [f64; 2],
    velocity: [f64; 2],
    post_at: [f64; 2],
    robot_v: [f64; 2],
    seed: u64,
) -> Option<f64> {
    let world = World::new(vec![
        post(post_at, 0.1),
        Obstacle::moving("person", start, 0.25, velocity).unwrap(),
    ])
    .unwrap();
    let mut lidar = noisy_lidar(seed);
    let mut tracker = Tracker::new(TrackerConfig::default()).unwrap();
    let mut moving_from = None;
    for s in 0..40 {
        let t = s as f64 * 0.1;
        let pose = pose_at([0.0, 0.0, 0.0], robot_v, t);
        let ranges = lidar.scan(&world, pose, t).to_vec();
        let tracks = tracker.update(&scan_of(&lidar, &ranges), pose, t).unwrap();
        let at = [start[0] + velocity[0] * t, start[1] + velocity[1] * t];
        let person = track_near(tracks, at);
        if moving_from.is_none() && person.is_some_and(|p| p.moving) {
            moving_from = Some(t);
        }
        let post = track_near(tracks, post_at);
        assert!(!post.is_some_and(|p| p.moving), "t {t}: {post:?}");
    }
    moving_from
}

#[test]
fn a_slow_walker_is_moving_within_two_seconds() {
    // 0.4 m/s, below twice the filter's settled standard deviation of the speed (0.23 m/s):
    // moving by rule 6's mean speed over the last second, with 0.01 m range noise, from a
    // robot standing or driving at 0.5 m/s; a post beside the way stays static
    for (robot_v, seed) in [([0.0, 0.0], 3), ([0.5, 0.0], 4)] {
        let moving_from = person_moving_from([3.0, -1.5], [0.0, 0.4], [2.0, 1.5], robot_v, seed);
        let t = moving_from.expect("the walker is never moving");
        assert!(t <= 2.0, "moving only from {t} s");
    }
}

#[test]
fn a_person_coming_into_range_is_moving_about_two_thirds_of_a_second_later() {
    // walking at 1 m/s at a robot standing, from beyond the 4 m lidar's range: a track starts
    // once the body's ends lie 0.05 m within the range (not the 0.2 m of a cluster break), and
    // is moving 0.3 m on; a post at the edge of the range stays static
    let range = LidarConfig::default().range_max;
    let mut delays = Vec::new();
    for seed in 0..8 {
        let start = [range + 2.0, 0.0];
        let moving_from =
            person_moving_from(start, [-1.0, 0.0], [0.5, range - 0.2], [0.0, 0.0], seed);
        // the near side comes within range at 1.75 s
        delays.push(moving_from.expect("the walker is never moving") - 1.75);
    }
    // (with the 0.2 m margin: 0.75 s or more in every run)
    let mean = delays.iter().sum::<f64>() / delays.len() as f64;
    assert!(
        mean <= 0.7 && delays.iter().all(|&d| d <= 0.8),
        "moving after coming into range: {delays:.2?} s"
    );
}
