//! People crossing, coming head-on and overtaking, with and without the tracker's prediction
//! (`Simulation::set_prediction`: the governor keeps clear of where each moving track will be;
//! `docs/ALGORITHM.md`, "Tracking"): the Jackal-like robot at v_max 1.0 m/s, d_s 0.1 m,
//! default mode, 1440-beam lidar with 0.01 m noise, five variants a family (when the person
//! comes, or where across the corridor). The table is printed (`-- --nocapture`).

use fuzzyavoid::sim::{
    EpisodeConfig, LidarConfig, Obstacle, ObstacleShape, Outcome, Simulation, World,
};
use fuzzyavoid::{Circle, Controller, Footprint, Params};

fn jackal() -> Footprint {
    Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap()
}

struct Case {
    family: &'static str,
    people: Vec<Obstacle>,
    walls: bool,
}

fn person(center: [f64; 2], velocity: [f64; 2]) -> Obstacle {
    Obstacle::moving("person", center, 0.3, velocity).unwrap()
}

/// The families, five variants each (when the person comes, or where across the corridor).
fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    for speed in [0.5, 1.0, 1.5] {
        for side in [-1.0, 1.0] {
            for dt in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                // crossing x = 4 at about the time the robot gets there (5 s)
                let y0 = side * speed * (5.0 + dt);
                v.push(Case {
                    family: match ((speed * 2.0) as i32, side > 0.0) {
                        (1, false) => "crossing 0.5 from the right",
                        (1, true) => "crossing 0.5 from the left",
                        (2, false) => "crossing 1.0 from the right",
                        (2, true) => "crossing 1.0 from the left",
                        (3, false) => "crossing 1.5 from the right",
                        _ => "crossing 1.5 from the left",
                    },
                    people: vec![person([4.0, -y0], [0.0, side * speed])],
                    walls: false,
                });
            }
        }
    }
    for y in [-0.4, -0.2, 0.0, 0.2, 0.4] {
        v.push(Case {
            family: "head-on, 2.5 m corridor",
            people: vec![person([9.0, y], [-1.0, 0.0])],
            walls: true,
        });
    }
    for y in [-0.6, -0.3, 0.0, 0.3, 0.6] {
        v.push(Case {
            family: "overtaken at 1.5",
            people: vec![person([-1.5, y], [1.5, 0.0])],
            walls: true,
        });
    }
    v
}

#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    runs: usize,
    reached: usize,
    hit_moving: usize,
    hit_still: usize,
    min_clearance: f64,
}

/// The Jackal-like robot's controller at `v_max`, `d_s` 0.1 m, default mode.
fn jackal_controller(v_max: f64) -> Controller {
    let params = Params {
        v_max,
        safe_distance: 0.1,
        ..Params::default()
    };
    Controller::new(jackal(), params).unwrap()
}

fn run(case: &Case, predict: bool, seed: u64) -> (Outcome, bool, f64) {
    run_with(case, predict, seed, jackal_controller(1.0))
}

fn run_with(case: &Case, predict: bool, seed: u64, ctrl: Controller) -> (Outcome, bool, f64) {
    let fp = jackal();
    let mut obstacles = case.people.clone();
    if case.walls {
        for y in [-1.25, 1.25] {
            obstacles.push(
                Obstacle::new(
                    "wall",
                    ObstacleShape::Segment {
                        a: [-4.0, y],
                        b: [14.0, y],
                    },
                )
                .unwrap(),
            );
        }
    }
    let mut sim = Simulation::builder(fp, ctrl, [8.0, 0.0])
        .world(World::new(obstacles).unwrap())
        .lidar(LidarConfig {
            noise_std: 0.01,
            seed,
            ..LidarConfig::default()
        })
        .episode(EpisodeConfig {
            max_time: 30.0,
            goal_tolerance: 0.3,
            ..EpisodeConfig::new([8.0, 0.0])
        })
        .build()
        .unwrap();
    sim.set_prediction(predict);
    let r = sim.run();
    // was the robot moving when it touched? (a person walking into a robot that stands is
    // counted apart)
    let last = r.trajectory.last().unwrap();
    let moving = last.vx.hypot(last.vy) > 0.05;
    (r.outcome, moving, r.min_clearance)
}

#[test]
fn people_crossing_head_on_and_overtaking_with_and_without_prediction() {
    let cases = cases();
    let mut table: Vec<(&str, [Tally; 2])> = Vec::new();
    for (k, case) in cases.iter().enumerate() {
        let i = match table.iter().position(|(f, _)| *f == case.family) {
            Some(i) => i,
            None => {
                let fresh = Tally {
                    min_clearance: f64::INFINITY,
                    ..Tally::default()
                };
                table.push((case.family, [fresh, fresh]));
                table.len() - 1
            }
        };
        for (j, predict) in [false, true].into_iter().enumerate() {
            let (outcome, moving, clearance) = run(case, predict, k as u64);
            let t = &mut table[i].1[j];
            t.runs += 1;
            t.reached += usize::from(outcome == Outcome::Reached);
            if outcome == Outcome::Collided {
                if moving {
                    t.hit_moving += 1;
                } else {
                    t.hit_still += 1;
                }
            }
            t.min_clearance = t.min_clearance.min(clearance);
        }
    }
    eprintln!("family | predict off: reached / hit moving / hit standing / min clearance | predict on: ...");
    for (f, [off, on]) in &table {
        eprintln!(
            "{f} | {}/{} {} {} {:.3} | {}/{} {} {} {:.3}",
            off.reached,
            off.runs,
            off.hit_moving,
            off.hit_still,
            off.min_clearance,
            on.reached,
            on.runs,
            on.hit_moving,
            on.hit_still,
            on.min_clearance
        );
    }
    // without prediction the moving robot touches a person crossing at walking speed; with
    // it, not where the person is no faster than the robot may go (the bar); the
    // overtaking is not solved (a person walking 1.5 m/s from 1.5 m behind reaches the robot
    // before any motion can take it out of the way) but asserted at the end: the robot is at
    // rest when the person arrives
    let row = |f: &str| {
        table
            .iter()
            .find(|(g, _)| *g == f)
            .map(|(_, t)| *t)
            .unwrap()
    };
    for f in [
        "crossing 0.5 from the right",
        "crossing 0.5 from the left",
        "crossing 1.0 from the right",
        "crossing 1.0 from the left",
    ] {
        let [off, on] = row(f);
        assert!(
            off.hit_moving > 0,
            "{f}: no contact without prediction either: {off:?}"
        );
        assert_eq!(
            on.hit_moving, 0,
            "{f}: the moving robot touched the person: {on:?}"
        );
        assert!(on.reached >= off.reached, "{f}: {on:?} against {off:?}");
    }
    // and a crossing person no faster than v_max stays d_s / 2 clear of the robot, which
    // reaches its goal every time (the governor does not let it stop in the person's lane)
    for f in [
        "crossing 0.5 from the right",
        "crossing 0.5 from the left",
        "crossing 1.0 from the right",
        "crossing 1.0 from the left",
    ] {
        let [_, on] = row(f);
        assert!(on.min_clearance >= 0.05, "{f}: {on:?}");
        assert_eq!(on.reached, on.runs, "{f}: {on:?}");
    }
    // a person faster than the robot crossing, or walking straight at it down the corridor:
    // D12's escape swerves on with the robot's momentum (braking would stop it in their
    // way), and the governor lets it (it checks the escape against the walls alone): reached
    // every time without a contact, where without prediction the moving robot is hit
    for f in [
        "crossing 1.5 from the right",
        "crossing 1.5 from the left",
        "head-on, 2.5 m corridor",
    ] {
        let [off, on] = row(f);
        assert!(off.hit_moving > 0, "{f}: {off:?}");
        assert_eq!(on.hit_moving + on.hit_still, 0, "{f}: {on:?}");
        assert_eq!(on.reached, on.runs, "{f}: {on:?}");
    }
    // overtaken with no way past: D12's passive safety has the robot at rest when the person
    // walks into it, where without prediction it is still driving on
    let [off, on] = row("overtaken at 1.5");
    assert!(off.hit_moving > 0, "{off:?}");
    assert_eq!(on.hit_moving, 0, "overtaken: touched while moving: {on:?}");
}

#[test]
fn the_navigation_map_leaves_out_the_returns_of_moving_tracks() {
    use fuzzyavoid::nav::NavConfig;
    // a person crossing 3 m ahead while the robot drives on: with prediction the person's
    // way is left (nearly) free in the map once the track moves; without it the person is
    // drawn into the map as a still obstacle wherever it is seen, a trail that stays until
    // rays sweep it clear
    let occupied_under_person = |predict: bool| -> usize {
        let ctrl = jackal_controller(0.5);
        let world = World::new(vec![person([3.0, -3.0], [0.0, 1.0])]).unwrap();
        let mut sim = Simulation::builder(jackal(), ctrl, [8.0, 0.0])
            .world(world)
            .lidar(LidarConfig::default())
            .episode(EpisodeConfig {
                max_time: 6.0,
                ..EpisodeConfig::new([8.0, 0.0])
            })
            .navigation(Some(NavConfig::DEFAULT))
            .build()
            .unwrap();
        sim.set_prediction(predict);
        let mut count = 0;
        while sim.step() == Outcome::Running {
            // the strip the person walks along (x 2.6-3.4 m, y -2.5-2.5 m), on a 5 cm
            // lattice: nothing else is there
            let grid = sim.navigator().unwrap().grid();
            for i in -8..=8 {
                for j in -50..=50 {
                    if grid.is_occupied(3.0 + i as f64 * 0.05, j as f64 * 0.05) {
                        count += 1;
                    }
                }
            }
        }
        count
    };
    let (off, on) = (occupied_under_person(false), occupied_under_person(true));
    eprintln!(
        "occupied lattice points on the person's way, summed over the cycles: off {off}, on {on}"
    );
    assert!(
        off >= 50,
        "without prediction the person is in the map: {off}"
    );
    assert!(on * 4 < off, "with prediction: {on} against {off}");
}

#[test]
fn a_person_crossing_faster_than_the_robot_is_escaped_with_its_momentum() {
    // crossing at 1.5 m/s (faster than v_max): braking from 1 m/s takes 1 m and leaves the
    // robot in the person's way; D12's escape swerves on (or back) from the robot's velocity
    // instead. With the departure off (prediction still on) some variants end in contact.
    let cases: Vec<Case> = cases()
        .into_iter()
        .filter(|c| c.family.starts_with("crossing 1.5"))
        .collect();
    assert_eq!(cases.len(), 10);
    let mut contacts = [0usize; 2];
    let mut reached = [0usize; 2];
    for (k, case) in cases.iter().enumerate() {
        for (j, evade) in [false, true].into_iter().enumerate() {
            let mut ctrl = jackal_controller(1.0);
            let mut p = *ctrl.params();
            p.departures.evade = evade;
            ctrl = Controller::new(jackal(), p).unwrap();
            let (outcome, moving, _) = run_with(case, true, 100 + k as u64, ctrl);
            contacts[j] += usize::from(outcome == Outcome::Collided && moving);
            reached[j] += usize::from(outcome == Outcome::Reached);
        }
    }
    eprintln!("crossing at 1.5 m/s, D12 off / on: contacts while moving {contacts:?}, reached {reached:?}");
    assert!(
        contacts[0] > 0,
        "no contact without the escape either: {contacts:?}"
    );
    assert_eq!(
        contacts[1], 0,
        "the escaping robot touched the person: {contacts:?}"
    );
    assert_eq!(reached[1], cases.len(), "{reached:?}");
}
