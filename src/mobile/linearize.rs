//! Feedback linearisation of a point P ahead of the rear axle, P = (x + ε cos θ, y + ε sin θ),
//! for the unicycle (ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω) and the bicycle (θ̇ = v tan φ / ℓ): the
//! input map Ṗ = M(θ)·(v, ω) is inverted symbolically, the closed loop Ṗ = (v_xP, v_yP) is
//! checked exactly, and the state the output does not fix (θ) is reported with its dynamics.

use super::MobileError;
use crate::expr::{diff, parse, subs, Expr, Normalizer, Symbol};
use crate::linalg::{is_zero, solve};

/// The models `linearize` takes.
pub const MODELS: &[&str] = &["unicycle", "bicycle"];

#[derive(Clone, Debug)]
pub struct Linearization {
    pub model: String,
    /// The controlled point P.
    pub point: [Expr; 2],
    /// The input map M(θ): Ṗ = M·(v, ω).
    pub input_map: [[Expr; 2]; 2],
    pub v: Expr,
    pub omega: Expr,
    /// The steering angle (bicycle only): φ = atan(ℓ ω / v).
    pub phi: Option<Expr>,
    /// Ṗ under the law, in normal form: exactly (v_xP, v_yP).
    pub closed_loop: [Expr; 2],
    /// The states the output leaves free, with their dynamics under the law.
    pub hidden_states: Vec<(Symbol, Expr)>,
}

fn e(s: &str) -> Expr {
    parse(s).expect("built-in expression")
}

/// Derives the linearising law for `model`.
pub fn linearize(model: &str) -> Result<Linearization, MobileError> {
    if !MODELS.contains(&model) {
        return Err(MobileError::UnknownModel {
            model: model.to_string(),
            what: Some("linearize"),
            expected: MODELS,
        });
    }
    let (x, y, theta) = (Symbol::new("x"), Symbol::new("y"), Symbol::new("theta"));
    let (v, omega, phi) = (Symbol::new("v"), Symbol::new("omega"), Symbol::new("phi"));
    let q = [x, y, theta];
    // q̇ = f(q, u) with the unicycle's inputs; for the bicycle, ω stands for v tan φ / ℓ.
    let f = [e("v*cos(theta)"), e("v*sin(theta)"), e("omega")];
    let point = [e("x + eps*cos(theta)"), e("y + eps*sin(theta)")];
    let mut norm = Normalizer::new();
    // Ṗ = Σ ∂P/∂q_j f_j, linear in (v, ω): M's columns are its coefficients.
    let pdot: Vec<Expr> = point
        .iter()
        .map(|p| {
            let terms = q.iter().zip(&f).map(|(qj, fj)| diff(*p, *qj) * *fj);
            norm.normalize(Expr::add_all(terms.collect::<Vec<_>>()))
        })
        .collect();
    let coefficient = |n: &mut Normalizer, expr: Expr, u: Symbol| n.normalize(diff(expr, u));
    let input_map = [
        [
            coefficient(&mut norm, pdot[0], v),
            coefficient(&mut norm, pdot[0], omega),
        ],
        [
            coefficient(&mut norm, pdot[1], v),
            coefficient(&mut norm, pdot[1], omega),
        ],
    ];
    let m = vec![input_map[0].to_vec(), input_map[1].to_vec()];
    let target = [Expr::sym("vxP"), Expr::sym("vyP")];
    let u = solve(&m, &target).ok_or(MobileError::Singular("input map"))?;
    let law = [(v, u[0]), (omega, u[1])];
    let mut closed_loop = [Expr::zero(), Expr::zero()];
    for i in 0..2 {
        closed_loop[i] = norm.normalize(subs(pdot[i], &law));
        if !is_zero(&mut norm, closed_loop[i] - target[i]) {
            return Err(MobileError::LawCheck(format!(
                "the law does not close the loop on P's component {i}"
            )));
        }
    }
    let mut hidden = vec![(theta, u[1])];
    let phi_law = if model == "bicycle" {
        // θ̇ = v tan φ / ℓ = ω  ⇒  φ = atan(ℓ ω / v); check θ̇ = ω by substitution.
        let law = (Expr::sym("l") * u[1] / u[0]).atan();
        let theta_dot = subs(e("v*tan(phi)/l"), &[(v, u[0]), (phi, law)]);
        if !is_zero(&mut norm, theta_dot - u[1]) {
            return Err(MobileError::LawCheck(
                "the steering law does not give the heading rate".into(),
            ));
        }
        hidden = vec![(theta, norm.normalize(theta_dot))];
        Some(law)
    } else {
        None
    };
    Ok(Linearization {
        model: model.to_string(),
        point,
        input_map,
        v: u[0],
        omega: u[1],
        phi: phi_law,
        closed_loop,
        hidden_states: hidden,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::equivalent;

    #[test]
    fn the_seeds_laws() {
        let l = linearize("unicycle").unwrap();
        assert!(equivalent(l.v, e("vxP*cos(theta) + vyP*sin(theta)")));
        assert!(equivalent(
            l.omega,
            e("(vyP*cos(theta) - vxP*sin(theta))/eps")
        ));
        assert!(l.phi.is_none());
        let b = linearize("bicycle").unwrap();
        let phi = b.phi.unwrap();
        let expected =
            e("atan(l*(vyP*cos(theta) - vxP*sin(theta))/(eps*(vxP*cos(theta) + vyP*sin(theta))))");
        // Compare the tangents: atan is one-to-one.
        assert!(equivalent(phi.tan(), expected.tan()));
        assert_eq!(b.hidden_states[0].0, Symbol::new("theta"));
        assert!(linearize("car").is_err());
    }
}
