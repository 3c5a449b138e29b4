use slungwheel_optimizer::envelope::{GridSize, minimize, minimize_certified};
fn main() {
    let p = slungwheel_optimizer::problem::Problem::from_file(std::path::Path::new(
        "problems/container-8x8x20.toml",
    ))
    .unwrap();
    let wheel = model::Wheel {
        shape: model::WheelShape::Disk,
        fraction: 0.05,
        radius: 3.5,
        spin: 60.0,
    };
    let mass = p.system.mass(&wheel);
    for mode in model::Mode::ALL {
        let f = |fl: &model::FlightCondition, l: f64| {
            stability::quartic_eta(&model::quartic(mode, &mass, fl, l))
        };
        let m = minimize(&p.system, &p.envelope, GridSize::default(), &f);
        let c = minimize_certified(&p.system, &p.envelope, GridSize::default(), &f);
        println!("{mode:?} {:?}\n   cert {:?}", m, c);
        let f2 = |fl: &model::FlightCondition, l: f64| {
            -slungwheel_optimizer::spin::lateral_spin_interval(&mass, fl, l, 0.01).lo
        };
        let m = minimize(&p.system, &p.envelope, GridSize::default(), &f2);
        println!("  slo {:?}", m);
        let f3 = |fl: &model::FlightCondition, l: f64| {
            slungwheel_optimizer::spin::lateral_spin_interval(&mass, fl, l, 0.01).hi
        };
        let m = minimize(&p.system, &p.envelope, GridSize::default(), &f3);
        println!("  shi {:?}", m);
    }
}
