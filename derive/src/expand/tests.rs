//! Tests of `expand.rs`.

use super::*;
use denavit::generate::generate_robot_tokens;
use denavit::model::{parse_source, parse_source_with};

fn expand(attr: TokenStream) -> String {
    robot(
        attr,
        quote!(
            pub struct PrArm;
        ),
    )
    .to_string()
}

/// The macro's expansion of `file` against the tokens of `denavit generate` for it.
fn assert_parity(path: &str, name: &str) -> String {
    let macro_out = expand(quote!(file = #path));
    let src = std::fs::read_to_string(path).expect("example");
    let robot = parse_source(&src, name).expect("parses");
    let file_out = generate_robot_tokens(&robot, "PrArm", Parameterisation::File)
        .expect("generates")
        .to_string();
    assert!(
        macro_out.starts_with(&file_out),
        "the macro's expansion of {name} differs from the generated file's tokens"
    );
    assert!(macro_out[file_out.len()..].contains("include_bytes"));
    file_out
}

/// The macro and `denavit generate` give the same struct and impl.
#[test]
fn parity_with_the_generated_file() {
    assert_parity("../examples/pr_arm.toml", "pr_arm.toml");
}

/// The file form derives on a scratch thread: the expansion's thread keeps no expression, and
/// the inline form's keeps only those of its attributes (not the derivation's thousands).
#[test]
fn an_expansion_keeps_no_expressions() {
    let _ = denavit::expr::parse("x").expect("parses");
    let before = denavit::expr::Expr::arena_size();
    let out = expand(quote!(file = "../examples/urdf/ur5.urdf"));
    assert!(out.contains("fn mass_matrix"), "generated");
    assert_eq!(denavit::expr::Expr::arena_size(), before);
    let inline = robot(
        quote!(gravity = [0.0, -g, 0.0]),
        quote!(
            #[joint(revolute, a = l1, mass = m1, com = [-l1 / 2.0, 0.0, 0.0], inertia(zz = i1))]
            #[joint(revolute, a = l2, mass = m2, com = [-l2 / 2.0, 0.0, 0.0], inertia(zz = i2))]
            pub struct TwoLink {
                g: f64,
                l1: f64,
                l2: f64,
                m1: f64,
                m2: f64,
                i1: f64,
                i2: f64,
            }
        ),
    )
    .to_string();
    assert!(inline.contains("fn mass_matrix"), "{inline}");
    let grown = denavit::expr::Expr::arena_size() - before;
    assert!(grown < 200, "the inline expansion kept {grown} nodes");
}

/// A URDF file through the macro gives the tokens of `denavit generate` too.
#[test]
fn parity_with_the_generated_file_for_a_urdf() {
    let tokens = assert_parity("../examples/urdf/ur5.urdf", "ur5.urdf");
    assert!(
        tokens.contains("pub const NV : usize = 6"),
        "the UR5 has six joints"
    );
    // Mimic joints are not coordinates: the gripper's 7 joints give 4.
    let tokens = assert_parity(
        "../tests/data/urdf/mimic_gripper.urdf",
        "mimic_gripper.urdf",
    );
    assert!(
        tokens.contains("pub const NV : usize = 4"),
        "the gripper has four free joints"
    );
}

/// `floating_base = true` gives the floating-base robot of `denavit generate --floating-base`;
/// it is refused in the inline form and takes a boolean.
#[test]
fn floating_base_in_the_file_form() {
    let path = "../examples/urdf/solo12.urdf";
    let out = expand(quote!(file = #path, floating_base = true));
    let src = std::fs::read_to_string(path).expect("example");
    let robot = parse_source_with(&src, "solo12.urdf", true).expect("parses");
    let file_out = generate_robot_tokens(&robot, "PrArm", Parameterisation::File)
        .expect("generates")
        .to_string();
    assert!(
        out.starts_with(&file_out),
        "the macro's floating-base expansion differs"
    );
    assert!(
        file_out.contains("pub const NQ : usize = 19"),
        "nq = nv + 1"
    );
    let inline = expand(quote!(gravity = [0.0, 0.0, -9.81], floating_base = true));
    assert!(inline.contains("is for the file form"), "{inline}");
    let bad = expand(quote!(file = #path, floating_base = "yes"));
    assert!(bad.contains("takes `true` or `false`"), "{bad}");
}

/// The expansion for the seed's arm, formatted, as a reviewed snapshot.
#[test]
fn expansion_snapshot() {
    let out = robot(
        quote!(file = "../examples/pr_arm.toml"),
        quote!(
            pub struct PrArm;
        ),
    );
    let file: syn::File = syn::parse2(out).expect("the expansion parses");
    let text = prettyplease::unparse(&file);
    // The include_bytes! path is absolute; keep the snapshot free of this machine's folders.
    let text = text
        .lines()
        .filter(|l| !l.contains("include_bytes!"))
        .collect::<Vec<_>>()
        .join("\n");
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../snapshots/macro"),
    );
    settings.set_prepend_module_to_snapshot(false);
    settings.set_description(
        "#[denavit_derive::robot(file = \"../examples/pr_arm.toml\")] pub struct PrArm;",
    );
    settings.bind(|| insta::assert_snapshot!("pr_arm__macro_expansion", text));
}

/// The impl blocks of an expansion, as token text.
fn impls(out: TokenStream) -> Vec<String> {
    let file: syn::File = syn::parse2(out).expect("the expansion parses");
    file.items
        .iter()
        .filter_map(|i| match i {
            syn::Item::Impl(imp) => Some(quote!(#imp).to_string()),
            _ => None,
        })
        .collect()
}

fn inline_pr_arm() -> TokenStream {
    robot(
        quote!(convention = "dh", gravity = [-g, 0.0, 0.0]),
        quote!(
            #[joint(prismatic, name = "d1", theta = 0.0, a = a1, alpha = FRAC_PI_2, mass = m1)]
            #[joint(revolute, name = "theta2", d = 0.0, a = 0.0, alpha = 0.0, mass = m2, com = [l2, 0.0, 0.0], inertia(zz = I2))]
            /// The seed's arm, written inline.
            #[derive(Clone, Debug)]
            pub struct PrArm {
                pub m1: f64,
                pub m2: f64,
                pub a1: f64,
                pub l2: f64,
                pub I2: f64,
                pub g: f64,
            }
        ),
    )
}

/// The inline form of the seed's arm gives the same impl as its robot file, and keeps the
/// user's struct as written (minus the #[joint] attributes).
#[test]
fn inline_form_parity_with_the_file_form() {
    let inline = inline_pr_arm();
    let text = inline.to_string();
    assert!(!text.contains("compile_error"), "{text}");
    let file = robot(
        quote!(file = "../examples/pr_arm.toml"),
        quote!(
            pub struct PrArm;
        ),
    );
    let (a, b) = (impls(inline.clone()), impls(file));
    assert_eq!(a.len(), 2, "the robot's impl and its link enum's");
    assert_eq!(a, b, "the inline form's impl differs from the file form's");
    let parsed: syn::File = syn::parse2(inline).expect("parses");
    let syn::Item::Struct(s) = &parsed.items[0] else {
        panic!("the struct comes first")
    };
    assert!(s.attrs.iter().all(|a| !a.path().is_ident("joint")));
    assert!(s.attrs.iter().any(|a| a.path().is_ident("doc")));
    let order: Vec<String> = s
        .fields
        .iter()
        .map(|f| f.ident.as_ref().unwrap().to_string())
        .collect();
    assert_eq!(order, ["m1", "m2", "a1", "l2", "I2", "g"]);
}

/// Several mistakes: each is its own error, and the struct plus a stand-in impl remain.
#[test]
fn inline_errors_are_collected() {
    let out = robot(
        quote!(gravity = [0.0, 0.0, -g]),
        quote!(
            #[joint(revolute, alfa = 1.0, mass = m)]
            #[joint(rotary, mass = x)]
            #[joint(prismatic, mass = m, com = [1.0, 2.0])]
            pub struct Arm {
                pub g: f64,
                pub m: f64,
                pub unused: f64,
                pub n: i32,
            }
        ),
    )
    .to_string();
    for expected in [
        "unknown key `alfa` in #[joint(...)], did you mean `alpha`?",
        "unknown joint type `rotary`: expected `revolute` or `prismatic`, or did you mean the key `rotor`?",
        "unknown symbol `x`",
        "found 2 values",
        "field `unused` is not used by the robot",
        "field `n` is `i32`",
    ] {
        assert!(out.contains(expected), "no `{expected}` in {out}");
    }
    assert!(out.contains("pub struct Arm"));
    assert!(out.contains("pub const DOF : usize = 3"));
    assert!(!out.contains("# [joint"));
}

#[test]
fn errors_point_at_the_users_tokens() {
    assert!(expand(quote!(fil = "x.toml"))
        .contains("unknown key `fil` in #[robot(...)], did you mean `file`?"));
    assert!(expand(quote!()).contains("missing `file"));
    assert!(expand(quote!(file = "no/such.toml")).contains("cannot read"));
    assert!(expand(quote!(
        file = "../examples/pr_arm.toml",
        parameters = "mine"
    ))
    .contains("unknown parameterisation `mine`"));
    // The fallback keeps the struct, so code that names it still compiles.
    assert!(expand(quote!(fil = "x")).contains("pub struct PrArm"));
    let out = robot(
        quote!(file = "../examples/pr_arm.toml"),
        quote!(
            pub struct PrArm {
                x: f64,
            }
        ),
    );
    assert!(out.to_string().contains("goes on a unit struct"));
}

/// Nesting that would overflow a thread's stack in syn's parser (300 levels of parentheses did
/// on a 2 MiB test thread in a release build) is an error at the tokens, never a crash: in the
/// attribute, in a `#[joint]` attribute, in the item; and too many tokens are refused at once.
#[test]
fn deep_nesting_anywhere_is_an_error_not_a_crash() {
    let deep = |n: usize| -> TokenStream {
        format!("{}l2{}", "(".repeat(n), ")".repeat(n))
            .parse()
            .expect("tokens")
    };
    let minus: TokenStream = format!("{}l2", "- ".repeat(5000)).parse().expect("tokens");
    for value in [deep(300), deep(8000), minus] {
        let out = robot(
            quote!(gravity = [0.0, #value, 0.0]),
            quote!(
                pub struct Deep;
            ),
        )
        .to_string();
        assert!(
            out.contains("nested too deeply"),
            "{}",
            &out[..out.len().min(300)]
        );
        let joint = quote!(
            #[joint(revolute, a = #value, mass = m1)]
            pub struct Deep;
        );
        let out = robot(quote!(gravity = [0.0, -g, 0.0]), joint).to_string();
        assert!(
            out.contains("nested too deeply"),
            "{}",
            &out[..out.len().min(300)]
        );
    }
    let item: TokenStream = format!(
        "pub struct Deep {{ x: {}f64{} }}",
        "Vec<".repeat(3000),
        ">".repeat(3000)
    )
    .parse()
    .expect("tokens");
    let out = robot(quote!(file = "../examples/pr_arm.toml"), item).to_string();
    assert!(
        out.contains("goes on a unit struct"),
        "{}",
        &out[..out.len().min(300)]
    );
    let huge = deep(30000);
    let out = robot(
        quote!(gravity = [0.0, #huge, 0.0]),
        quote!(
            pub struct Deep;
        ),
    )
    .to_string();
    assert!(out.contains("more than the 20000"), "{out}");
}
