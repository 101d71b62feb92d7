//! `lane`: a lane change's steering corrected by the car's sensed place on the road, as a
//! driver steers by the lane lines rather than by a wheel angle learned by heart.
//!
//! The grammar's lane change is an S-curve of fixed wheel steps (two out, four through, two
//! back). How far that moves the car grows with the square of its speed: 0.5 to 0.8 m at
//! 25–40 km/h on the simulated car, where a lane is 3.5 m. So on a plant that senses a car
//! ([`Plant::car`](crate::plant::Plant::car)), each turn of a lane change but the last ends at
//! the wheel angle a [`LaneGuide`] asks for instead of the model's: the guide follows a
//! minimum-jerk path from where the car was when the lane change began to the next lane's
//! centre, over the turns' planned time, with the path's lateral acceleration fed forward and
//! the sensed offset and heading fed back. The last turn goes to the model's angle (straight
//! ahead), so the task ends where the model says. The grammar, its terminals and the model do
//! not change; the executor compares the wheel with the guided angle while it is guided.
//!
//! Not here: judging where the car ended (the harness does, from the task's intent).

use crate::plant::CarReading;
use crate::task::Side;

/// How fast a turn closes the car's predicted offset from the path, s: a time constant of
/// about three turns, slow enough for a wheel set once a turn.
pub const CLOSING_S: f64 = 1.5;
/// The double integral of a minimum-jerk ramp from 1 to 0 and from 0 to 1 over a unit time:
/// ∫₀¹(1 − u)(1 − s(u))du and ∫₀¹(1 − u)s(u)du, s(u) = 10u³ − 15u⁴ + 6u⁵.
const RAMP_START: f64 = 0.5 - RAMP_END;
/// See [`RAMP_START`].
const RAMP_END: f64 = 1.0 / 7.0;
/// Below this speed the steering is taken as at this speed, m/s (the kinematic steering law
/// divides by the speed squared).
const MIN_SPEED_MPS: f64 = 2.0;

/// The largest lateral acceleration a guided lane change plans for, m/s²: a brisk driver's
/// (lane changes on motorways stay under about 0.2 g; drivers rate 2 m/s² comfortable).
pub const MAX_LATERAL_MPS2: f64 = 2.0;
/// How much of the wheel's limit the path's peak may use: the rest is the feedback's.
const FEED_FORWARD_SHARE: f64 = 0.6;
/// The longest a guided lane change may take, s (a lane change at a crawl).
pub const MAX_DURATION_S: f64 = 20.0;
/// The peak of a minimum-jerk step's acceleration over its distance / duration² (at
/// u = (3 − √3)/6).
const MIN_JERK_PEAK: f64 = 5.7735;

/// A lane change in progress: the path it follows and how far the wheel may go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneGuide {
    from_m: f64,
    to_m: f64,
    start_s: f64,
    duration_s: f64,
    max_wheel_rad: f64,
}

/// Where the path is at a time: offset, its rate and its acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PathPoint {
    offset_m: f64,
    rate_mps: f64,
    accel_mps2: f64,
}

impl LaneGuide {
    /// A lane change to `side` beginning `now_s`, its turns planned to take `duration_s`, the
    /// wheel kept within ±`max_wheel_rad` (the grammar's S-curve's own amplitude): from where
    /// the car is to the centre of the lane next to the one it is in.
    pub fn begin(
        car: &CarReading,
        side: Side,
        now_s: f64,
        duration_s: f64,
        max_wheel_rad: f64,
    ) -> LaneGuide {
        let width = car.lane_width_m;
        let lane = (car.lateral_offset_m / width).round();
        let to = match side {
            Side::Left => lane + 1.0,
            Side::Right => lane - 1.0,
        };
        LaneGuide {
            from_m: car.lateral_offset_m,
            to_m: to * width,
            start_s: now_s,
            duration_s: duration_s.max(0.1),
            max_wheel_rad,
        }
    }

    /// How long a lane change should take, s, at the car's speed: at least the turns' planned
    /// time, and long enough that the path's peak lateral acceleration stays within
    /// [`MAX_LATERAL_MPS2`] and within what part of the wheel's limit gives at this speed
    /// (a slow car needs more wheel for the same acceleration), at most [`MAX_DURATION_S`].
    pub fn duration_s(car: &CarReading, planned_s: f64, max_wheel_rad: f64) -> f64 {
        let v = car.speed_mps.abs().max(MIN_SPEED_MPS);
        let road_wheel = FEED_FORWARD_SHARE * max_wheel_rad / car.steering_ratio;
        let by_wheel = v * v * road_wheel.tan() / car.wheelbase_m;
        let accel = by_wheel.min(MAX_LATERAL_MPS2);
        let needed = (MIN_JERK_PEAK * car.lane_width_m / accel).sqrt();
        if needed.is_finite() {
            needed.clamp(planned_s, MAX_DURATION_S.max(planned_s))
        } else {
            planned_s
        }
    }

    /// The target lane's centre, m from the right lane's.
    pub fn target_m(&self) -> f64 {
        self.to_m
    }

    /// The path at `t_s`: a minimum-jerk step from `from_m` to `to_m` (at rest at both ends).
    fn path(&self, t_s: f64) -> PathPoint {
        let (d, big_t) = (self.to_m - self.from_m, self.duration_s);
        let u = ((t_s - self.start_s) / big_t).clamp(0.0, 1.0);
        let (u2, u3) = (u * u, u * u * u);
        PathPoint {
            offset_m: self.from_m + d * (10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2),
            rate_mps: d * (30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2) / big_t,
            accel_mps2: d * (60.0 * u - 180.0 * u2 + 120.0 * u3) / (big_t * big_t),
        }
    }

    /// The wheel angle, rad, that a turn starting `now_s` with the wheel at `wheel_rad` and
    /// ending `end_s` should end at. The car's lateral motion over the turn is predicted from
    /// its lateral acceleration now (speed × yaw rate) going over to what its kinematic
    /// steering gives at the turn's end (v²·θ/(L·ratio)) along the turn's minimum-jerk ramp,
    /// and the angle chosen so that at the turn's end the car's
    /// lateral rate is the path's, plus what closes its predicted offset from the path in
    /// [`CLOSING_S`]. For the turn before the last (`then_last_s`: the last turn's duration,
    /// which takes the wheel back to straight ahead), the angle is the one after which that
    /// return leaves the car's lateral rate at the path's: the heading it ends with is what
    /// carries the car across the lane afterwards.
    pub fn wheel_goal_rad(
        &self,
        car: &CarReading,
        wheel_rad: f64,
        now_s: f64,
        end_s: f64,
        then_last_s: Option<f64>,
    ) -> f64 {
        let v = car.speed_mps.abs().max(MIN_SPEED_MPS);
        // Lateral acceleration per wheel angle, m/s² per rad.
        let gain = v * v / (car.wheelbase_m * car.steering_ratio);
        let h = (end_s - now_s).max(1e-3);
        let rate = car.speed_mps * car.heading_rad.sin();
        // The lateral acceleration now: the car's, not the wheel's (it lags the wheel).
        let a0 = car.speed_mps * car.yaw_rate_rad_s;
        let a0 = if a0.is_finite() { a0 } else { gain * wheel_rad };
        let y = car.lateral_offset_m;
        let wheel = match then_last_s {
            Some(last_s) => {
                let target = self.path(end_s + last_s).rate_mps;
                (target - rate - h * a0 / 2.0) / (gain * (h + last_s) / 2.0)
            }
            None => {
                let ahead = self.path(end_s);
                // Over a minimum-jerk ramp from a0 to gain·w1: the rate gains
                // h·(a0 + gain·w1)/2, the offset rate·h + h²·(0.357·a0 + 0.143·gain·w1).
                let free_rate = rate + h * a0 / 2.0;
                let free_offset = y + rate * h + h * h * RAMP_START * a0;
                let want = ahead.rate_mps + (ahead.offset_m - free_offset) / CLOSING_S;
                (want - free_rate) / (gain * h / 2.0 + gain * h * h * RAMP_END / CLOSING_S)
            }
        };
        if wheel.is_finite() {
            wheel.clamp(-self.max_wheel_rad, self.max_wheel_rad)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    fn car(speed_mps: f64, offset_m: f64, heading_rad: f64) -> CarReading {
        CarReading {
            speed_mps,
            engine_rpm: 2000.0,
            idle_rpm: 750.0,
            stall_rpm: 500.0,
            clutch_bite_travel: 0.55,
            clutch_engaged_travel: 0.25,
            lateral_offset_m: offset_m,
            heading_rad,
            yaw_rate_rad_s: 0.0,
            lane_width_m: 3.5,
            steering_ratio: 15.0,
            wheelbase_m: 2.5,
        }
    }

    #[test]
    fn the_path_goes_from_the_lane_it_began_in_to_the_next_ones_centre() {
        let guide = LaneGuide::begin(&car(20.0, 0.3, 0.0), Side::Left, 10.0, 8.0, 0.5);
        assert_eq!(guide.target_m(), 3.5);
        let (start, end) = (guide.path(10.0), guide.path(18.0));
        assert_eq!((start.offset_m, start.rate_mps), (0.3, 0.0));
        assert!((end.offset_m - 3.5).abs() < 1e-12 && end.rate_mps.abs() < 1e-12);
        // From the left lane (offset 3.4), right goes back to the right lane's centre.
        let back = LaneGuide::begin(&car(20.0, 3.4, 0.0), Side::Right, 0.0, 8.0, 0.5);
        assert_eq!(back.target_m(), 0.0);
    }

    #[test]
    fn the_wheel_steers_toward_the_path_less_at_speed_and_within_its_limit() {
        let guide = LaneGuide::begin(&car(10.0, 0.0, 0.0), Side::Left, 0.0, 8.0, 0.5);
        // Early on, the path accelerates left: the wheel goes left, a quarter as far at twice
        // the speed.
        let slow = guide.wheel_goal_rad(&car(10.0, 0.0, 0.0), 0.0, 0.0, 1.0, None);
        let fast = guide.wheel_goal_rad(&car(20.0, 0.0, 0.0), 0.0, 0.0, 1.0, None);
        assert!(slow > 0.0 && fast > 0.0, "{slow} {fast}");
        assert!((slow / fast - 4.0).abs() < 0.01, "{slow} against {fast}");
        // Already past the path and heading left: it steers right.
        let past = guide.wheel_goal_rad(&car(10.0, 1.0, 0.1), 0.0, 0.0, 1.0, None);
        assert!(past < 0.0, "{past}");
        // Far off at a crawl: the limit, not more; a NaN reading steers straight.
        let limited = guide.wheel_goal_rad(&car(0.5, -3.0, 0.0), 0.0, 0.0, 1.0, None);
        assert_eq!(limited, 0.5);
        let nan = guide.wheel_goal_rad(&car(f64::NAN, 0.0, 0.0), 0.0, 0.0, 1.0, None);
        assert_eq!(nan, 0.0);
        // Before the last turn: the angle whose return to straight ahead leaves the car
        // moving along the road (the path at rest by then), from a leftward drift: right.
        let drifting = car(10.0, 3.4, 0.02);
        let before_last = guide.wheel_goal_rad(&drifting, 0.0, 7.0, 7.5, Some(0.5));
        assert!(before_last < 0.0, "{before_last}");
    }
}
