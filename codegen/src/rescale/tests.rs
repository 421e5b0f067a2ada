use super::*;
use crate::emit::Input;

fn input(g: &mut Graph, name: &str) -> NodeId {
    g.push(Op::Input(Input::Field(name.into())))
}

fn int(n: NodeId) -> (NodeId, Power) {
    (n, Power::Int(1))
}

/// The value of node `o`, each input named `x<k>` set to 0.3 + 0.37·k.
fn eval(g: &Graph, o: NodeId) -> f64 {
    g.values(|x| match x {
        Input::Field(n) => 0.3 + 0.37 * n[1..].parse::<f64>().expect("x<k>"),
        _ => f64::NAN,
    })[o]
}

/// Links of a chain with constant twists: each turns three vectors (ω, ω̇, v̇ say) by the joint's angle
/// (sθ, cθ of input x<k>) and then by the constant twist (c, s); the outputs are each link's
/// vectors weighted by a mass, as a link's force would be.
fn twisted_chain(links: usize) -> (Graph, Vec<NodeId>) {
    let mut g = Graph::default();
    let mut k = 0;
    let mut next = |g: &mut Graph| {
        k += 1;
        input(g, &format!("x{k}"))
    };
    let mut vectors: Vec<[NodeId; 3]> = (0..3)
        .map(|_| [next(&mut g), next(&mut g), next(&mut g)])
        .collect();
    let mut outputs = Vec::new();
    for link in 0..links {
        let q = next(&mut g);
        let (s, c) = (g.push(Op::Sin(q)), g.push(Op::Cos(q)));
        let alpha = 0.3 + 0.4 * link as f64;
        let (sa, ca) = alpha.sin_cos();
        let mass = 1.5 + link as f64;
        for v in &mut vectors {
            let [x, y, z] = *v;
            // Rz(θ)ᵀ
            let cx = g.push(Op::Mul(1.0, vec![int(c), int(x)]));
            let sy = g.push(Op::Mul(1.0, vec![int(s), int(y)]));
            let x1 = g.push(Op::Add(0.0, vec![(cx, 1.0), (sy, 1.0)]));
            let sx = g.push(Op::Mul(1.0, vec![int(s), int(x)]));
            let cy = g.push(Op::Mul(1.0, vec![int(c), int(y)]));
            let y1 = g.push(Op::Add(0.0, vec![(sx, -1.0), (cy, 1.0)]));
            // Rx(α)ᵀ
            let y2 = g.push(Op::Add(0.0, vec![(y1, ca), (z, sa)]));
            let z2 = g.push(Op::Add(0.0, vec![(y1, -sa), (z, ca)]));
            *v = [x1, y2, z2];
            for e in *v {
                outputs.push(g.push(Op::Add(0.0, vec![(e, mass)])));
            }
        }
    }
    (g, outputs)
}

#[test]
fn scaled_nodes_keep_every_output_value() {
    let (g, outs) = twisted_chain(4);
    let (h, scaled) = rescale(&g, &outs).expect("a constant twist's rows are worth scaling");
    for (o, s) in outs.iter().zip(&scaled) {
        let (a, b) = (eval(&g, *o), eval(&h, *s));
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{a} against {b}");
    }
}

#[test]
fn a_twists_rows_cost_one_multiply_add_each_once_scaled() {
    let (g, outs) = twisted_chain(4);
    let before = crate::lower::lower(&g, &outs, "v").stats;
    let (h, scaled) = rescale(&g, &outs).expect("scaled");
    let after = crate::lower::lower(&h, &scaled, "v").stats;
    // Each of the 3 vectors × 4 links had two rows of two multiplications; scaled, one each
    // (12 × 2 saved), the joint's rotation takes the twist's factor into sθ and cθ once per link
    // for the three vectors (3 × 2 more after the first link), and the outputs' masses take the
    // divisors (a multiplication each, as before).
    assert!(
        after.mul + 16 <= before.mul,
        "{} multiplications scaled against {}",
        after.mul,
        before.mul
    );
    assert!(after.instructions() <= before.instructions());
    // The co-factors: one node c·sθ (or c·cθ) shared by the two vectors' products.
    let cofactors = h
        .nodes
        .iter()
        .filter(|op| {
            matches!(op, Op::Mul(k, fs) if fs.len() == 1 && *k != 1.0
            && matches!(h.nodes[fs[0].0], Op::Sin(_) | Op::Cos(_)))
        })
        .count();
    let products_of_trig = h
        .nodes
        .iter()
        .filter(|op| {
            matches!(op, Op::Mul(_, fs) if fs.len() == 2
                && fs.iter().any(|(f, _)| matches!(h.nodes[*f], Op::Mul(_, ref g) if g.len() == 1)))
        })
        .count();
    assert!(
        cofactors > 0 && products_of_trig >= 2 * cofactors,
        "{cofactors} co-factors for {products_of_trig} products"
    );
}

#[test]
fn a_sines_argument_and_an_output_keep_their_values() {
    let mut g = Graph::default();
    let [y, z, w] = ["x1", "x2", "x3"].map(|n| input(&mut g, n));
    // sin(0.3·y + 0.7·z) and the row itself as an output: neither may be scaled; nor the base
    // of a square root (0.6·y + 0.2·z). The row 0.45·y + 0.15·z that a weighted sum adds is
    // worth scaling.
    let row = g.push(Op::Add(0.0, vec![(y, 0.3), (z, 0.7)]));
    let sine = g.push(Op::Sin(row));
    let other = g.push(Op::Add(0.0, vec![(y, 0.6), (z, 0.2)]));
    let third = g.push(Op::Add(0.0, vec![(y, 0.45), (z, 0.15)]));
    let weighted = g.push(Op::Add(0.0, vec![(third, 2.5), (w, 1.0)]));
    let root = g.push(Op::Mul(
        1.0,
        vec![(other, Power::Sqrt), int(sine), int(weighted)],
    ));
    let outs = [root, row];
    let (h, scaled) = rescale(&g, &outs).expect("the weighted row is worth scaling");
    for (o, s) in outs.iter().zip(&scaled) {
        assert!((eval(&g, *o) - eval(&h, *s)).abs() < 1e-14);
    }
    // What the sine and the square root read.
    let read: Vec<(NodeId, f64)> = (0..h.nodes.len())
        .flat_map(|i| match &h.nodes[i] {
            Op::Sin(a) => vec![(*a, eval(&g, row))],
            Op::Mul(_, fs) => fs
                .iter()
                .filter(|(_, p)| *p == Power::Sqrt)
                .map(|(f, _)| (*f, eval(&g, other)))
                .collect(),
            _ => Vec::new(),
        })
        .collect();
    assert_eq!(read.len(), 2, "{:?}", h.nodes);
    for (node, value) in read {
        assert!((eval(&h, node) - value).abs() < 1e-15);
    }
}

#[test]
fn a_graph_with_nothing_to_save_is_left_as_it_is() {
    let mut g = Graph::default();
    let [a, b, c] = ["x1", "x2", "x3"].map(|n| input(&mut g, n));
    let ab = g.push(Op::Mul(1.0, vec![int(a), int(b)]));
    let s = g.push(Op::Add(0.0, vec![(ab, 1.0), (c, 1.0)]));
    assert!(rescale(&g, &[s]).is_none());
}

/// A product whose coefficient comes out within rounding of 1 (49 · (1/49) is
/// 0.9999999999999999) is written with coefficient 1, as the cost model counts it: not a
/// multiplication by 0.9999999999999999.
#[test]
fn a_coefficient_within_rounding_of_one_is_one() {
    let mut g = Graph::default();
    let x = input(&mut g, "x1");
    let scaling = Scaling {
        out: g.clone(),
        id: vec![x],
        scale: vec![1.0 / 49.0, 1.0],
        cofactors: HashMap::new(),
        pushed: HashMap::new(),
    };
    assert_ne!(49.0 * (1.0 / 49.0), 1.0);
    for (c, want) in [
        (49.0, 1.0),
        (-49.0, -1.0),
        (98.0, 2.0 * 49.0 * (1.0 / 49.0)),
    ] {
        let Op::Mul(k, _) = scaling.product(1, c, &[int(x)], false) else {
            panic!("a product")
        };
        assert_eq!(k, want, "coefficient {c}");
    }
}

/// x·2, x·3 and x·5 summed, each product divided by its own constant: the products are x itself
/// (no node of their own) and the sum one term, 10·x (one multiplication where there were three).
#[test]
fn products_made_one_by_their_divisors_are_one_term() {
    let mut g = Graph::default();
    let x = input(&mut g, "x1");
    let p: Vec<NodeId> = [2.0, 3.0, 5.0]
        .iter()
        .map(|&c| g.push(Op::Mul(c, vec![int(x)])))
        .collect();
    let sum = g.push(Op::Add(0.5, p.iter().map(|&t| (t, 1.0)).collect()));
    let a = Analysis::of(&g, &[sum]);
    let (out, outs) = scaled(&a, vec![1.0, 2.0, 3.0, 5.0, 1.0], &[sum]);
    assert_eq!(out.nodes.len(), 2, "{:?}", out.nodes);
    assert_eq!(out.nodes[outs[0]], Op::Add(0.5, vec![(0, 10.0)]));
    assert!((eval(&out, outs[0]) - eval(&g, sum)).abs() <= 1e-12);
}
