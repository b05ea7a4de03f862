//! The navigation layer in the loop: the final approach, an unreachable goal, the carrot kept in
//! line of sight, and recovery from a passage the controller will not take.

use fuzzyavoid::nav::{carrot, carrot_in_sight, remaining_length, NavConfig, NavState};
use fuzzyavoid::sim::{
    EpisodeConfig, EpisodeResult, LidarConfig, MotionConfig, Obstacle, ObstacleShape, Outcome,
    Simulation, World,
};
use fuzzyavoid::{Circle, Controller, Footprint, Params};

#[path = "common/grids.rs"]
mod grids;
use grids::{new_lidar, observe, scan_of};

fn jackal() -> Footprint {
    Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap()
}

/// The controller's defaults with `d_s` 0.1 m (as in the BARN runs).
fn jackal_params() -> Params {
    Params {
        safe_distance: 0.1,
        ..Params::default()
    }
}

/// A circular post named "post".
fn post(center: [f64; 2], radius: f64) -> Obstacle {
    Obstacle::new("post", ObstacleShape::Circle { center, radius }).unwrap()
}

fn wall(name: &str, a: [f64; 2], b: [f64; 2]) -> Obstacle {
    Obstacle::new(name, ObstacleShape::Segment { a, b }).unwrap()
}

fn simulation(world: World, start: [f64; 3], episode: EpisodeConfig, params: Params) -> Simulation {
    let fp = jackal();
    let ctrl = Controller::new(fp.clone(), params).unwrap();
    let (lidar, motion) = (LidarConfig::default(), MotionConfig::default());
    Simulation::new(fp, ctrl, world, start, lidar, motion, episode).unwrap()
}

fn run(
    world: World,
    start: [f64; 3],
    episode: EpisodeConfig,
    params: Params,
    nav: Option<NavConfig>,
) -> EpisodeResult {
    let mut s = simulation(world, start, episode, params);
    s.set_navigation(nav).unwrap();
    s.run()
}

/// A closed room of walls from `lo` to `hi` (world frame), with a door of `door` \[m\] in the
/// middle of its east wall when `door > 0`.
fn room(lo: [f64; 2], hi: [f64; 2], door: f64) -> World {
    let mid = 0.5 * (lo[1] + hi[1]);
    let mut walls = vec![
        wall("south", lo, [hi[0], lo[1]]),
        wall("north", hi, [lo[0], hi[1]]),
        wall("west", [lo[0], hi[1]], lo),
    ];
    if door > 0.0 {
        walls.push(wall("east-a", [hi[0], lo[1]], [hi[0], mid - 0.5 * door]));
        walls.push(wall("east-b", [hi[0], mid + 0.5 * door], hi));
    } else {
        walls.push(wall("east", [hi[0], lo[1]], hi));
    }
    World::new(walls).unwrap()
}

/// The time the robot origin takes from first coming within `d` of `goal` to the end.
fn time_from(r: &EpisodeResult, goal: [f64; 2], d: f64) -> f64 {
    let first = r
        .trajectory
        .iter()
        .find(|s| ((s.x - goal[0]).powi(2) + (s.y - goal[1]).powi(2)).sqrt() <= d)
        .expect("the robot came within d of the goal");
    r.time - first.t
}

#[test]
fn the_last_metre_takes_at_most_three_seconds_at_half_a_metre_per_second() {
    let goal = [4.0, 0.0];
    let params = Params {
        v_max: 0.5,
        safe_distance: 0.1,
        ..Params::default()
    };
    let episode = EpisodeConfig::new(goal);
    let with = run(
        World::new(vec![]).unwrap(),
        [0.0, 0.0, 0.0],
        episode,
        params,
        Some(NavConfig::DEFAULT),
    );
    assert_eq!(with.outcome, Outcome::Reached, "{with:?}");
    let last = time_from(&with, goal, 1.0);
    assert!(last <= 3.0, "the last metre took {last:.2} s");
    // it stops there: no overshoot past the tolerance on the way in
    let beyond = with.trajectory.iter().map(|s| s.x).fold(f64::MIN, f64::max);
    assert!(beyond <= goal[0] + 0.1, "overshot to x = {beyond}");
    // the controller alone crawls (eq. 6: the speed falls with the goal distance)
    let without = run(
        World::new(vec![]).unwrap(),
        [0.0, 0.0, 0.0],
        episode,
        params,
        None,
    );
    assert_eq!(without.outcome, Outcome::Reached);
    let alone = time_from(&without, goal, 1.0);
    assert!(alone > 2.0 * last, "alone {alone:.2} s, with {last:.2} s");
}

#[test]
fn a_robot_penned_in_ends_unreachable_within_ten_seconds() {
    // the robot in a closed 3 x 3 m pen, the goal outside it (beyond the map's window)
    let world = room([-1.5, -1.5], [1.5, 1.5], 0.0);
    let episode = EpisodeConfig {
        max_time: 60.0,
        ..EpisodeConfig::new([8.0, 0.0])
    };
    let params = jackal_params();
    let r = run(
        world.clone(),
        [0.0, 0.0, 0.0],
        episode,
        params,
        Some(NavConfig::DEFAULT),
    );
    assert_eq!(
        r.outcome,
        Outcome::Unreachable,
        "{:?} at {} s",
        r.outcome,
        r.time
    );
    assert!(r.time <= 10.0, "declared at {} s", r.time);
    assert!(!r.collided);
    // without the navigation layer the same episode runs on until stuck or the time limit
    let alone = run(world, [0.0, 0.0, 0.0], episode, params, None);
    assert_ne!(alone.outcome, Outcome::Unreachable);
    assert!(alone.time > 10.0);
}

#[test]
fn a_goal_in_a_room_is_reached_through_its_door_or_ends_unreachable_without_one() {
    // the goal at the centre of a 2 x 2 m room, the robot outside it. With a 1.2 m door on the
    // far side the navigator goes round to it; closed, the map shows the room closed only
    // once the robot has gone round it
    for (door, outcome, by) in [
        (1.2, Outcome::Reached, 90.0),
        (0.0, Outcome::Unreachable, 45.0),
    ] {
        let episode = EpisodeConfig {
            goal_tolerance: 0.2,
            max_time: 90.0,
            ..EpisodeConfig::new([4.0, 0.0])
        };
        let world = room([3.0, -1.0], [5.0, 1.0], door);
        let r = run(
            world,
            [0.0, 0.0, 0.0],
            episode,
            jackal_params(),
            Some(NavConfig::DEFAULT),
        );
        assert_eq!(
            r.outcome, outcome,
            "door {door}: {:?} at {} s",
            r.outcome, r.time
        );
        assert!(r.time <= by, "door {door}: ended at {} s", r.time);
        assert!(r.min_clearance >= 0.05, "door {door}: {}", r.min_clearance);
    }
}

#[test]
fn the_navigation_layer_off_in_both_modes_changes_nothing() {
    // set_navigation(None) is the plain controller, bit for bit
    for mode in [fuzzyavoid::Mode::Default, fuzzyavoid::Mode::Paper] {
        let params = Params {
            mode,
            ..Params::default()
        };
        let world = World::new(vec![wall("w", [2.0, -0.5], [2.0, 0.5])]).unwrap();
        let episode = EpisodeConfig::new([4.0, 0.3]);
        let a = run(world.clone(), [0.0, 0.0, 0.0], episode, params, None);
        let b = simulation(world, [0.0, 0.0, 0.0], episode, params).run();
        assert_eq!(a.trajectory, b.trajectory);
        assert_eq!(a.recoveries, 0);
    }
}

#[test]
fn a_pocket_whose_exit_is_too_narrow_ends_unreachable_at_once() {
    // the robot in a pocket whose only exit (0.66 m) is narrower than the planner's lethal width
    // (0.7 m): the map closes the goal off from the first scans
    let world = World::new(vec![
        wall("back", [2.0, -1.0], [2.0, 1.0]),
        wall("left", [-1.0, 1.0], [2.0, 1.0]),
        wall("right", [-1.0, -1.0], [2.0, -1.0]),
        wall("rear-a", [-1.0, -1.0], [-1.0, -0.33]),
        wall("rear-b", [-1.0, 0.33], [-1.0, 1.0]),
    ])
    .unwrap();
    let episode = EpisodeConfig {
        max_time: 100.0,
        ..EpisodeConfig::new([4.0, 0.0])
    };
    let params = jackal_params();
    let r = run(
        world,
        [0.5, 0.0, 0.0],
        episode,
        params,
        Some(NavConfig::DEFAULT),
    );
    assert!(!r.collided, "{r:?}");
    assert_eq!(
        r.outcome,
        Outcome::Unreachable,
        "{:?} at {} s",
        r.outcome,
        r.time
    );
    assert!(r.time < 5.0, "declared at {} s", r.time);
}

#[test]
fn a_robot_that_stops_moving_is_recovered_then_given_up_on() {
    use fuzzyavoid::nav::recovery::{BACKOFF_TIME, MAX_RECOVERIES, NO_PROGRESS_TIME, STUCK_TIME};
    use fuzzyavoid::nav::Navigator;
    // a wall with a gap ahead; the "robot" drives 1 m, then no longer moves whatever it is told
    let world = gap_wall();
    let mut nav = Navigator::new(&jackal(), 0.1, NavConfig::DEFAULT).unwrap();
    let mut lidar = new_lidar(LidarConfig::default().range_max);
    let goal = [6.0, 0.0];
    let (mut first, mut blocks, mut backed, mut given_up) = (None, 0, false, None);
    for k in 0..800 {
        let t = k as f64 * 0.1;
        let pose = [(0.05 * k as f64).min(1.0), 0.0, 0.0];
        let ranges = lidar.scan(&world, pose, t).to_vec();
        let g = nav
            .goal_for(pose, &scan_of(&lidar, &ranges), t, goal)
            .unwrap();
        if nav.state() == NavState::BackingOff {
            backed = true;
            // the back-off point is behind the robot, on the way it came
            assert!(g.target[0] < pose[0] - 0.3, "{:?}", g.target);
        }
        if nav.recoveries() > 0 && first.is_none() {
            first = Some(t);
        }
        blocks = blocks.max(nav.blocks().len());
        if nav.state().is_final() {
            given_up = Some(t);
            break;
        }
    }
    // it stopped at t = 2 s; the first recovery comes STUCK_TIME later
    let first = first.expect("a recovery");
    assert!(
        (first - (2.0 + STUCK_TIME)).abs() <= 0.25,
        "first recovery at {first} s"
    );
    assert!(backed && blocks > 0);
    assert_eq!(nav.state(), NavState::Stuck);
    // each try after a back-off gets STUCK_TIME of its own: it gives up when the goal has come
    // no nearer for NO_PROGRESS_TIME, before the MAX_RECOVERIES-th recovery
    let given_up = given_up.expect("given up");
    assert!(
        (given_up - (1.0 + NO_PROGRESS_TIME)).abs() <= 1.05,
        "gave up at {given_up} s"
    );
    let per = BACKOFF_TIME + STUCK_TIME;
    let expected = ((NO_PROGRESS_TIME - STUCK_TIME - 1.0) / per).floor() as u32 + 1;
    assert_eq!(nav.recoveries(), expected.min(MAX_RECOVERIES + 1));
}

/// The Jackal-like costs (lethal 0.35 m, band 0.48 m) of `world` mapped from three `poses` in a
/// window of `size` metres.
fn costs_seen_from(world: &World, size: f64, poses: [[f64; 3]; 3]) -> fuzzyavoid::nav::Costmap {
    use fuzzyavoid::nav::{CostConfig, Costmap, GridConfig, OccupancyGrid};
    let mut grid = OccupancyGrid::new(GridConfig {
        resolution: 0.05,
        size,
        ..GridConfig::default()
    })
    .unwrap();
    let mut lidar = new_lidar(LidarConfig::default().range_max);
    for (k, pose) in poses.into_iter().enumerate() {
        observe(&mut grid, &mut lidar, world, pose, k as f64 * 0.1);
    }
    let mut costs = Costmap::new(CostConfig {
        inscribed: 0.35,
        band: 0.48,
        weight: 3.0,
        unknown: 0.1,
    })
    .unwrap();
    costs.update(&grid);
    costs
}

#[test]
fn the_carrot_stays_in_line_of_sight_round_a_corner() {
    // a post at (1, 0.6); the path goes under it, then bends up past it
    let world = World::new(vec![post([1.0, 0.6], 0.1)]).unwrap();
    let costs = costs_seen_from(
        &world,
        6.0,
        [[0.0, 0.0, 0.0], [1.6, 0.0, 0.0], [1.6, 1.2, 0.0]],
    );
    // a path that goes under the post and then up beside it
    let path = vec![[0.0, 0.0], [1.6, 0.0], [1.6, 2.0]];
    let far = carrot(&path, [0.0, 0.0], 2.0).unwrap();
    // the plain carrot (1.6, 0.4) is seen across the post's lethal zone
    assert!(!costs.segment_ok([0.0, 0.0], far, 1.0));
    let seen = carrot_in_sight(&path, [0.0, 0.0], 2.0, &costs).unwrap();
    assert!(costs.segment_ok([0.0, 0.0], seen, 1.0), "{seen:?}");
    assert!(
        seen[0] > 0.5,
        "the carrot backs off only as far as it must: {seen:?}"
    );
    // and the way still to go is measured along the path
    assert!((remaining_length(&path, [0.0, 0.0]) - 3.6).abs() < 1e-12);
    assert!((remaining_length(&path, [1.6, 1.0]) - 1.0).abs() < 1e-12);
}

#[test]
fn beside_a_narrow_passage_the_carrot_is_first_the_way_onto_the_paths_line() {
    use fuzzyavoid::nav::CARROT_COST_SLACK;
    // two posts make a passage 0.8 m wide at y = 2; the path goes straight through its middle
    let world = World::new(vec![post([-0.5, 2.0], 0.1), post([0.5, 2.0], 0.1)]).unwrap();
    let costs = costs_seen_from(
        &world,
        8.0,
        [[0.0, 0.0, 0.0], [0.0, 1.4, 0.0], [0.0, 2.6, 0.0]],
    );
    let path = vec![[0.0, 0.0], [0.0, 4.0]];
    let middle = costs.cost_at(0.0, 2.0).unwrap();
    assert!(
        middle > 0.3 && middle < 0.9,
        "the passage is in the soft band: {middle}"
    );
    // on the path's line the carrot is the full lookahead ahead
    let on_line = carrot_in_sight(&path, [0.0, 1.4], 2.0, &costs).unwrap();
    assert!(
        (on_line[1] - 3.4).abs() < 1e-9 && on_line[0].abs() < 1e-9,
        "{on_line:?}"
    );
    // 12 cm beside it, the straight way to that carrot would pass the right post closer than
    // the path does, though outside its lethal zone
    let here = [0.12, 1.4];
    let far = carrot(&path, here, 2.0).unwrap();
    assert!(costs.segment_ok(here, far, 1.0));
    assert!(!costs.segment_ok(here, far, middle + CARROT_COST_SLACK));
    // so the carrot goes no farther than the passage's middle, to which the straight way is
    // as good as the path
    let seen = carrot_in_sight(&path, here, 2.0, &costs).unwrap();
    assert!(seen[1] > 1.45 && seen[1] < 2.0 + 1e-9, "{seen:?}");
    assert!(
        costs.segment_ok(here, seen, middle + CARROT_COST_SLACK),
        "{seen:?}"
    );
}

#[test]
fn nav_states_read_well() {
    assert_eq!(NavState::Following.as_str(), "following");
    assert_eq!(NavState::BackingOff.as_str(), "backing_off");
    assert!(NavState::Unreachable.is_final() && NavState::Stuck.is_final());
    assert!(!NavState::Following.is_final());
    assert_eq!(Outcome::Unreachable.as_str(), "unreachable");
}

#[test]
fn a_waypoint_route_is_followed_in_order_with_and_without_the_planner() {
    let post = post([3.0, 0.0], 0.3);
    let world = World::new(vec![post]).unwrap();
    let route = vec![[2.0, 1.5], [4.0, -1.5]];
    let goal = [6.0, 0.0];
    let episode = EpisodeConfig {
        goal_tolerance: 0.2,
        max_time: 90.0,
        ..EpisodeConfig::new(goal)
    };
    for nav in [None, Some(NavConfig::DEFAULT)] {
        let mut s = simulation(world.clone(), [0.0, 0.0, 0.0], episode, jackal_params());
        s.set_navigation(nav).unwrap();
        s.set_waypoints(route.clone()).unwrap();
        let r = s.run();
        assert_eq!(r.outcome, Outcome::Reached, "nav {}: {r:?}", nav.is_some());
        assert_eq!(s.waypoints_passed(), 2);
        // each waypoint was passed within the tolerance, in order
        let pass = |w: [f64; 2]| {
            r.trajectory
                .iter()
                .position(|p| ((p.x - w[0]).powi(2) + (p.y - w[1]).powi(2)).sqrt() <= 0.2)
                .expect("passed")
        };
        assert!(pass(route[0]) < pass(route[1]));
        assert!(r.min_clearance >= 0.05, "{}", r.min_clearance);
    }
}

#[test]
fn the_goal_counts_only_after_the_last_waypoint() {
    // the goal lies on the way to the waypoint: the robot passes it, turns and comes back
    let episode = EpisodeConfig {
        goal_tolerance: 0.2,
        max_time: 60.0,
        ..EpisodeConfig::new([2.0, 0.0])
    };
    let direct = simulation(
        World::new(vec![]).unwrap(),
        [0.0; 3],
        episode,
        jackal_params(),
    )
    .run();
    let mut s = simulation(
        World::new(vec![]).unwrap(),
        [0.0; 3],
        episode,
        jackal_params(),
    );
    s.set_waypoints(vec![[4.0, 0.0]]).unwrap();
    let r = s.run();
    assert_eq!(r.outcome, Outcome::Reached);
    let far = r.trajectory.iter().map(|p| p.x).fold(f64::MIN, f64::max);
    assert!(far >= 3.8, "turned back at x = {far}");
    assert!(r.time > direct.time + 2.0, "{} vs {}", r.time, direct.time);
}

#[test]
fn bad_waypoints_are_named() {
    let world = World::new(vec![post([3.0, 0.0], 0.3)]).unwrap();
    let mut s = simulation(
        world,
        [0.0; 3],
        EpisodeConfig::new([5.0, 0.0]),
        jackal_params(),
    );
    for bad in [vec![[f64::NAN, 0.0]], vec![[1.0, 1.0], [3.0, 0.1]]] {
        let e = s.set_waypoints(bad).unwrap_err();
        assert_eq!(e.argument(), "waypoints", "{e}");
    }
    assert!(s.waypoints().is_empty());
}

#[test]
fn a_window_smaller_than_the_footprint_is_refused() {
    use fuzzyavoid::nav::Navigator;
    let small = NavConfig {
        size: 0.6,
        ..NavConfig::DEFAULT
    };
    let e = Navigator::new(&jackal(), 0.1, small).unwrap_err();
    assert_eq!(e.argument(), "size", "{e}");
    let mut s = simulation(
        World::new(vec![]).unwrap(),
        [0.0; 3],
        EpisodeConfig::new([2.0, 0.0]),
        jackal_params(),
    );
    assert_eq!(
        s.set_navigation(Some(small)).unwrap_err().argument(),
        "size"
    );
    assert!(s.navigator().is_none());
    // just large enough: 2 (reach + d_s) + 2 cells
    let fits = NavConfig {
        size: 2.0 * (jackal().reach() + 0.1) + 0.1 + 1e-9,
        ..NavConfig::DEFAULT
    };
    let mut nav = Navigator::new(&jackal(), 0.1, fits).unwrap();
    // a footprint that grew (an arm out) must still fit the window: refused, nothing changed
    let wide = Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
        Circle::new([0.0, 0.4], 0.1).unwrap(),
    ])
    .unwrap();
    assert_eq!(nav.set_footprint(&wide).unwrap_err().argument(), "size");
    assert!(nav.set_footprint(&jackal()).is_ok());
}

#[test]
fn with_recovery_on_the_navigator_not_the_episodes_window_says_stuck() {
    // a robot that can barely move (v_max 1 mm/s): within 0.05 m of where it was for the
    // episode's whole 10 s window from the start
    let world = World::new(vec![post([4.0, 2.0], 0.2)]).unwrap();
    let params = Params {
        v_max: 0.001,
        ..jackal_params()
    };
    let episode = EpisodeConfig {
        max_time: 120.0,
        ..EpisodeConfig::new([6.0, 0.0])
    };
    let without = NavConfig {
        recovery: false,
        ..NavConfig::DEFAULT
    };
    // recovery off: the window ends it as soon as it can
    let r = run(
        world.clone(),
        [0.0, 0.0, 0.0],
        episode,
        params,
        Some(without),
    );
    assert_eq!(r.outcome, Outcome::Stuck);
    assert!(r.time <= episode.stuck_window + 0.2, "{}", r.time);
    // recovery on: the navigator backs off, replans, and gives up after its own rules
    let mut s = simulation(world, [0.0, 0.0, 0.0], episode, params);
    s.set_navigation(Some(NavConfig::DEFAULT)).unwrap();
    let r = s.run();
    assert_eq!(r.outcome, Outcome::Stuck);
    assert!(r.time > 2.0 * episode.stuck_window, "{}", r.time);
    assert_eq!(s.navigator().unwrap().state(), NavState::Stuck);
}

/// A wall across x = 3 m with a 0.8 m gap at y = 0.
fn gap_wall() -> World {
    World::new(vec![
        wall("a", [3.0, -3.0], [3.0, -0.4]),
        wall("b", [3.0, 0.4], [3.0, 3.0]),
    ])
    .unwrap()
}

/// The robot of `a_robot_that_stops_moving_is_recovered_then_given_up_on` (1 m, then stopped
/// in front of a wall with a gap), under `config`: after each recovery, the `d_s` the rules are
/// to keep and the keep-out discs in force.
fn recoveries_of(config: NavConfig) -> Vec<(Option<f64>, usize)> {
    use fuzzyavoid::nav::Navigator;
    let world = gap_wall();
    let mut nav = Navigator::new(&jackal(), 0.1, config).unwrap();
    let mut lidar = new_lidar(LidarConfig::default().range_max);
    let mut seen = Vec::new();
    for k in 0..800 {
        let t = k as f64 * 0.1;
        let pose = [(0.05 * k as f64).min(1.0), 0.0, 0.0];
        let ranges = lidar.scan(&world, pose, t).to_vec();
        nav.goal_for(pose, &scan_of(&lidar, &ranges), t, [6.0, 0.0])
            .unwrap();
        if nav.recoveries() as usize > seen.len() {
            seen.push((nav.rules_safe_distance(), nav.blocks().len()));
        }
        if nav.state().is_final() {
            break;
        }
    }
    seen
}

#[test]
fn every_other_recovery_squeezes_the_rules_and_the_next_closes_the_passage() {
    let seen = recoveries_of(NavConfig::DEFAULT);
    // the last "recovery" is the one that gives up
    let tried = &seen[..seen.len() - 1];
    assert!(tried.len() >= 4, "{seen:?}");
    for (k, &(rules, blocks)) in tried.iter().enumerate() {
        if k % 2 == 0 {
            // the first, third, ...: the same passage once more, the rules keeping 3/4 of d_s
            let d = rules.unwrap_or_else(|| panic!("recovery {} did not squeeze", k + 1));
            assert!((d - 0.75 * 0.1).abs() < 1e-12, "{d}");
            assert_eq!(blocks, k / 2, "recovery {}: {seen:?}", k + 1);
        } else {
            // the next closes the passage and the rules keep all of d_s again
            assert_eq!(rules, None, "recovery {}", k + 1);
            assert_eq!(blocks, k / 2 + 1, "recovery {}: {seen:?}", k + 1);
        }
    }
    // squeeze = 1: every recovery closes the passage, the rules never change
    let plain = recoveries_of(NavConfig {
        squeeze: 1.0,
        ..NavConfig::DEFAULT
    });
    assert!(plain.iter().all(|&(rules, _)| rules.is_none()), "{plain:?}");
    // (a disc lapses after BLOCK_TIME: the first ones are all in force)
    let discs: Vec<usize> = plain.iter().take(3).map(|&(_, b)| b).collect();
    assert_eq!(discs, [1, 2, 3], "{plain:?}");
}

#[test]
fn a_squeeze_ends_once_the_robot_has_left_the_place() {
    use fuzzyavoid::nav::Navigator;
    let world = gap_wall();
    let mut nav = Navigator::new(&jackal(), 0.1, NavConfig::DEFAULT).unwrap();
    let mut lidar = new_lidar(LidarConfig::default().range_max);
    let (mut squeezed_at, mut ended_at) = (None, None);
    for k in 0..400 {
        let t = k as f64 * 0.1;
        // stopped at x = 1 m until the first recovery, then driven on through the gap
        let x = match squeezed_at {
            None => (0.05 * k as f64).min(1.0),
            Some(t0) => 1.0 + 0.5 * (t - t0),
        };
        let pose = [x, 0.0, 0.0];
        let ranges = lidar.scan(&world, pose, t).to_vec();
        nav.goal_for(pose, &scan_of(&lidar, &ranges), t, [8.0, 0.0])
            .unwrap();
        match (squeezed_at, nav.rules_safe_distance()) {
            (None, Some(_)) => squeezed_at = Some(t),
            (Some(_), None) if ended_at.is_none() => ended_at = Some(x),
            _ => {}
        }
    }
    assert!(squeezed_at.is_some(), "no squeeze");
    let x = ended_at.expect("the squeeze never ended");
    // it began at x = 1 m and ends 1.5 m on
    assert!((x - 2.5).abs() <= 0.06, "ended at x = {x}");
    assert!(NavConfig {
        squeeze: 0.4,
        ..NavConfig::DEFAULT
    }
    .validate()
    .unwrap_err()
    .to_string()
    .contains("squeeze"));
}
