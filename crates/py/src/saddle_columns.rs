//! The columns of `saddle_evaluate`, filled one saddle state at a time (a state is ~40
//! numbers, so holding 10⁶ of them before building the columns would double the memory
//! traffic).

use poise_saddle::{PotentialStatus, SaddleState};

use crate::arrays::{Col, Table};
use crate::saddle::side_code;

/// One growing column per output field (row-major for the (N, K) ones).
#[derive(Default)]
pub(crate) struct SaddleColumns {
    saddle_point: Vec<f64>,
    heading: Vec<f64>,
    cop_distance: Vec<f64>,
    com_ss: Vec<f64>,
    com_velocity_ss: Vec<f64>,
    side: Vec<i8>,
    out_of_reach: Vec<bool>,
    h_com: Vec<f64>,
    potential_energy: Vec<f64>,
    force: Vec<f64>,
    omega0: Vec<f64>,
    xcom: Vec<f64>,
    xcom_ss: Vec<f64>,
    com_inside: Vec<bool>,
    com_margin: Vec<f64>,
    com_nearest: Vec<f64>,
    xcom_inside: Vec<bool>,
    xcom_margin: Vec<f64>,
    xcom_nearest: Vec<f64>,
    bos_r_left: Vec<f64>,
    bos_r_right: Vec<f64>,
}

impl SaddleColumns {
    /// Room for `n` states.
    pub(crate) fn with_capacity(n: usize) -> Self {
        let f = |k: usize| Vec::with_capacity(k * n);
        Self {
            saddle_point: f(2),
            heading: f(1),
            cop_distance: f(1),
            com_ss: f(3),
            com_velocity_ss: f(3),
            side: Vec::with_capacity(n),
            out_of_reach: Vec::with_capacity(n),
            h_com: f(1),
            potential_energy: f(1),
            force: f(2),
            omega0: f(1),
            xcom: f(2),
            xcom_ss: f(2),
            com_inside: Vec::with_capacity(n),
            com_margin: f(1),
            com_nearest: f(2),
            xcom_inside: Vec::with_capacity(n),
            xcom_margin: f(1),
            xcom_nearest: f(2),
            bos_r_left: f(1),
            bos_r_right: f(1),
        }
    }

    /// Appends one state; `None` (a refused sample) is a row of NaN, side −1, false.
    pub(crate) fn push(&mut self, st: Option<&SaddleState>) {
        let Some(s) = st else {
            let nan = f64::NAN;
            for (col, k) in [
                (&mut self.saddle_point, 2),
                (&mut self.heading, 1),
                (&mut self.cop_distance, 1),
                (&mut self.com_ss, 3),
                (&mut self.com_velocity_ss, 3),
                (&mut self.h_com, 1),
                (&mut self.potential_energy, 1),
                (&mut self.force, 2),
                (&mut self.omega0, 1),
                (&mut self.xcom, 2),
                (&mut self.xcom_ss, 2),
                (&mut self.com_margin, 1),
                (&mut self.com_nearest, 2),
                (&mut self.xcom_margin, 1),
                (&mut self.xcom_nearest, 2),
                (&mut self.bos_r_left, 1),
                (&mut self.bos_r_right, 1),
            ] {
                col.extend(core::iter::repeat_n(nan, k));
            }
            self.side.push(-1);
            for b in [
                &mut self.out_of_reach,
                &mut self.com_inside,
                &mut self.xcom_inside,
            ] {
                b.push(false);
            }
            return;
        };
        let pot = s.potential.supported().copied();
        self.saddle_point
            .extend([s.frame.origin.x, s.frame.origin.y]);
        self.heading.push(s.frame.lambda);
        self.cop_distance.push(s.frame.cop_distance);
        self.com_ss.extend([s.com_ss.x, s.com_ss.y, s.com_ss.z]);
        self.com_velocity_ss.extend([
            s.com_velocity_ss.x,
            s.com_velocity_ss.y,
            s.com_velocity_ss.z,
        ]);
        self.side.push(side_code(s.side));
        self.out_of_reach
            .push(matches!(s.potential, PotentialStatus::OutOfReach { .. }));
        self.h_com.push(pot.map_or(f64::NAN, |p| p.h_com));
        self.potential_energy
            .push(pot.map_or(f64::NAN, |p| p.energy));
        self.force
            .extend(pot.map_or([f64::NAN; 2], |p| [p.force.x, p.force.y]));
        self.omega0.push(s.omega0);
        self.xcom.extend([s.xcom.x, s.xcom.y]);
        self.xcom_ss.extend([s.xcom_ss.x, s.xcom_ss.y]);
        self.com_inside.push(s.com_margin.inside);
        self.com_margin.push(s.com_margin.distance);
        self.com_nearest
            .extend([s.com_margin.nearest_ts.x, s.com_margin.nearest_ts.y]);
        self.xcom_inside.push(s.xcom_margin.inside);
        self.xcom_margin.push(s.xcom_margin.distance);
        self.xcom_nearest
            .extend([s.xcom_margin.nearest_ts.x, s.xcom_margin.nearest_ts.y]);
        self.bos_r_left.push(s.bos.r_left);
        self.bos_r_right.push(s.bos.r_right);
    }

    /// The output table, in `saddle_evaluate`'s documented column order.
    pub(crate) fn into_table(self, valid: Vec<bool>, errors: Vec<String>) -> Table {
        let mut t = Table::default();
        t.put("saddle_point", Col::Fk(self.saddle_point, 2))
            .f("heading", self.heading)
            .f("cop_distance", self.cop_distance)
            .put("com_ss", Col::Fk(self.com_ss, 3))
            .put("com_velocity_ss", Col::Fk(self.com_velocity_ss, 3))
            .put("side", Col::Code(self.side))
            .b("out_of_reach", self.out_of_reach)
            .f("h_com", self.h_com)
            .f("potential_energy", self.potential_energy)
            .put("force", Col::Fk(self.force, 2))
            .f("omega0", self.omega0)
            .put("xcom", Col::Fk(self.xcom, 2))
            .put("xcom_ss", Col::Fk(self.xcom_ss, 2))
            .b("com_inside", self.com_inside)
            .f("com_margin", self.com_margin)
            .put("com_nearest", Col::Fk(self.com_nearest, 2))
            .b("xcom_inside", self.xcom_inside)
            .f("xcom_margin", self.xcom_margin)
            .put("xcom_nearest", Col::Fk(self.xcom_nearest, 2))
            .f("bos_r_left", self.bos_r_left)
            .f("bos_r_right", self.bos_r_right)
            .b("valid", valid)
            .put("error", Col::S(errors));
        t
    }
}
