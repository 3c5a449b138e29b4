use nalgebra::Complex;
use slungwheel_stability::*;

fn report(a: &[f64]) {
    match try_roots(a) {
        Ok(r) => {
            let p = Poly::new(a.to_vec());
            let worst = r.iter().map(|x| p.eval_complex(x.value).norm() / Poly::new(a.iter().map(|c| c.abs()).collect()).eval(x.natural_frequency)).fold(0.0, f64::max);
            println!("{a:?}: ok worst rel |p|={worst:e}");
        }
        Err(e) => println!("{a:?}: {e}"),
    }
}

#[test]
fn explore() {
    for n in 2..=10 {
        for c in [1.0, -1.0, 1e6, -1e-6] {
            let mut a = vec![0.0; n + 1];
            a[0] = 1.0;
            a[n] = c;
            report(&a);
        }
    }
    // even polynomials
    let pairs = |ws: &[f64], sign: f64| ws.iter().fold(Poly::constant(1.0), |p, w| p.mul(&Poly::new(vec![1.0, 0.0, sign * w * w])));
    for ws in [&[1.0, 2.0][..], &[1.0, 2.0, 3.0], &[1.0, 10.0, 100.0, 1000.0], &[1.0, 1.0], &[0.5, 1.0, 2.0, 4.0]] {
        report(&pairs(ws, 1.0).coeffs);
        report(&pairs(ws, -1.0).coeffs);
    }
    // (λ+1)^8, (λ²+1)^4
    report(&(0..8).fold(Poly::constant(1.0), |p, _| p.mul(&Poly::new(vec![1.0, 1.0]))).coeffs);
    report(&(0..4).fold(Poly::constant(1.0), |p, _| p.mul(&Poly::new(vec![1.0, 0.0, 1.0]))).coeffs);
    let true_roots = [
        Complex::new(-1e-3, 0.0),
        Complex::new(-1.0, 0.0),
        Complex::new(-10.0, 1e4),
        Complex::new(-10.0, -1e4),
    ];
    let p = Poly::from_roots(&true_roots).scale(1e-6);
    println!("{:?}", p.coeffs);
    for (x, t) in roots(&p.coeffs).iter().zip(&true_roots) {
        println!("{:?} rel err {:e}", x.value, (x.value - t).norm() / t.norm());
    }
}
