//! Departure D12 `evade`: a controller told of a person walking at it steps out of the
//! person's lane (`Controller::set_movers`), in free space, instead of driving on to the goal.

use fuzzyavoid::safety::Mover;
use fuzzyavoid::{Circle, Controller, Footprint, LaserScan, Mode, Params};

fn controller(params: Params) -> Controller {
    let fp = Footprint::from_circles(vec![
        Circle::new([0.127, 0.0], 0.25).unwrap(),
        Circle::new([-0.127, 0.0], 0.25).unwrap(),
    ])
    .unwrap();
    Controller::new(fp, params).unwrap()
}

/// The command after ten cycles from rest, the goal 5 m ahead, nothing seen, `movers` told.
fn command(c: &mut Controller, movers: &[Mover]) -> (f64, f64) {
    let ranges = vec![f64::INFINITY; 720];
    let scan = LaserScan::new(
        &ranges,
        -std::f64::consts::PI,
        std::f64::consts::TAU / 720.0,
    );
    let mut last = (0.0, 0.0);
    for _ in 0..10 {
        c.set_movers(movers).unwrap();
        let cmd = c.step_scan_moving(&scan, [5.0, 0.0], None).unwrap();
        last = (cmd.vx, cmd.vy);
    }
    last
}

fn params() -> Params {
    Params {
        safe_distance: 0.1,
        v_max: 1.0,
        ..Params::default()
    }
}

#[test]
fn a_person_walking_at_the_robot_makes_it_step_aside() {
    // 2 m ahead, 0.1 m to the left of the robot's line, walking at it at 1 m/s
    let person = Mover {
        center: [2.0, 0.1],
        velocity: [-1.0, 0.0],
        radius: 0.3,
    };
    let mut c = controller(params());
    let (vx, vy) = command(&mut c, &[person]);
    assert!(vy < -0.2, "no step to the right: ({vx}, {vy})");
    // without the departure (and in paper mode) it drives on to the goal
    let mut p = params();
    p.departures.evade = false;
    let (vx_off, vy_off) = command(&mut controller(p), &[person]);
    assert!(vy_off.abs() < 0.05, "({vx_off}, {vy_off})");
    let paper = Params {
        mode: Mode::Paper,
        ..params()
    };
    let (_, vy_paper) = command(&mut controller(paper), &[person]);
    assert!(vy_paper.abs() < 0.05, "{vy_paper}");
    // a person whose lane clears the robot changes nothing
    let wide = Mover {
        center: [2.0, 1.5],
        ..person
    };
    let mut c = controller(params());
    assert_eq!(
        command(&mut c, &[wide]),
        command(&mut controller(params()), &[])
    );
}

#[test]
fn the_command_says_when_the_escape_replaced_the_translation() {
    // at 1 m/s, a person 1.1 m ahead and 2.5 m to the right crossing at 1.5 m/s: the held
    // command would meet them, so the escape takes over (and says so); with nobody near, or
    // the departure off, it does not
    let ranges = vec![f64::INFINITY; 720];
    let scan = LaserScan::new(
        &ranges,
        -std::f64::consts::PI,
        std::f64::consts::TAU / 720.0,
    );
    let crossing = Mover {
        center: [1.1, -2.5],
        velocity: [0.0, 1.5],
        radius: 0.3,
    };
    let step = |p: Params, movers: &[Mover]| {
        let mut c = controller(p);
        c.set_movers(movers).unwrap();
        c.step_scan_moving(&scan, [5.0, 0.0], Some([1.0, 0.0, 0.0]))
            .unwrap()
    };
    let esc = step(params(), &[crossing]);
    assert!(esc.safety.escaping, "{esc:?}");
    let plain = step(params(), &[]);
    assert!(!plain.safety.escaping);
    assert!((esc.vx, esc.vy) != (plain.vx, plain.vy));
    let mut off = params();
    off.departures.evade = false;
    assert!(!step(off, &[crossing]).safety.escaping);
}
