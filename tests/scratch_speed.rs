use avalanche_simsol::field::Units;
use avalanche_simsol::field::hazard::{Counts, Quantity, RowWork, Spec};
use avalanche_simsol::field::history::{Scan, Timeline};
use avalanche_simsol::field::map::{self, Frame, Grid, Projection, Thickness};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Simulation};
use std::time::Instant;

#[test]
fn speed() {
    let s = Scenario::from_file(std::path::Path::new("examples/physical_dam.toml")).unwrap();
    let rec = |s: &Scenario| {
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        sim.set_horizon(s.t_end);
        Timeline::record(&mut sim, s.t_end, &Budget::default()).unwrap()
    };
    let tl = rec(&s);
    let units = Units::new(s.params.scales, s.density);
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let ext = map::footprint_extent(&scan, &units, &Frame::default());
    let cell = (ext.xmax - ext.xmin).max(ext.ymax - ext.ymin) / 500.0;
    let cy = 0.5 * (ext.ymin + ext.ymax);
    let grid = Grid::new(500, 500, ext.xmin, cy - 250.0 * cell, cell).unwrap();
    let spec = Spec {
        quantity: Quantity::Pressure,
        thresholds: vec![1000.0, 30000.0],
        min_depth: 0.0,
        grid,
        x0: 0.0,
        y0: 0.0,
        projection: Projection::Plane,
        thickness: Thickness::Normal,
    };
    let mut c = Counts::new(spec).unwrap();
    let mut w = RowWork::default();
    let n = 200;
    let t0 = Instant::now();
    let mut tsolve = 0.0;
    for i in 0..n {
        let m = s.with("bed_rear_deg", 23.0 + 4.0 * i as f64 / n as f64).unwrap();
        let a = Instant::now();
        let tl = rec(&m);
        let scan = Scan::new(&tl, units.eps_xy()).unwrap();
        tsolve += a.elapsed().as_secs_f64();
        c.add(&scan, &m.params, m.density, &mut w);
    }
    let per = t0.elapsed().as_secs_f64() / n as f64;

    eprintln!(
        "cell {cell} m; per member {:.3} ms (solve+scan {:.3} ms); samples {}",
        per * 1e3,
        tsolve / n as f64 * 1e3,
        scan.times().len()
    );
    let t1 = Instant::now();
    let maps = map::peak_maps(&scan, &grid, &Frame::default(), &units);
    eprintln!(
        "peak maps of one member {:.3} s ({} threads)",
        t1.elapsed().as_secs_f64(),
        std::thread::available_parallelism().unwrap()
    );
    std::hint::black_box(maps);
}
