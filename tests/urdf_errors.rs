//! Bad URDF files: each mistake is an error of its kind at the line of the element (or attribute)
//! and with the key concerned, never a panic; hostile files (deep nesting, a long chain) do not
//! crash the reader.

use denavit::model::urdf::{parse_urdf, UrdfOptions};
use denavit::model::{ModelError, ModelErrorKind};

/// Line 1 `<robot>`, line 2 the base link, line 3 on: `body`, then `</robot>`.
fn urdf(body: &str) -> String {
    format!("<robot name=\"r\">\n<link name=\"base\"/>\n{body}\n</robot>\n")
}

const ARM: &str = "<joint name=\"j1\" type=\"revolute\">\n<parent link=\"base\"/>\n<child link=\"l1\"/>\n<axis xyz=\"0 0 1\"/>\n</joint>\n<link name=\"l1\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>";

fn error(text: &str) -> ModelError {
    parse_urdf(text, "bad.urdf", &UrdfOptions::default()).expect_err("an error")
}

fn at(e: &ModelError) -> (usize, &str) {
    (e.line(), e.key())
}

#[test]
fn the_arm_itself_reads() {
    let robot = parse_urdf(&urdf(ARM), "ok.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(robot.joint_names(), ["j1"]);
}

#[test]
fn not_xml_is_an_error_at_its_line() {
    let e = error("<robot name=\"r\">\n<link name=\"a\">\n</robot>\n");
    assert!(matches!(e.kind, ModelErrorKind::NotXml { .. }), "{e}");
    assert_eq!(e.line(), 3);
    let e = error("<model>\n</model>");
    assert!(e.to_string().contains("`<model>`"), "{e}");
}

#[test]
fn unknown_and_unsupported_joint_types() {
    let e = error(&urdf(&ARM.replace("revolute", "hinge")));
    assert_eq!(at(&e), (3, "joint[j1].type"));
    assert!(
        matches!(&e.kind, ModelErrorKind::UnknownChoice { found, .. } if found == "hinge"),
        "{e}"
    );
    let e = error(&urdf(&ARM.replace("revolute", "planar")));
    assert!(matches!(e.kind, ModelErrorKind::Unsupported { .. }), "{e}");
    assert_eq!(at(&e), (3, "joint[j1].type"));
}

#[test]
fn a_floating_joint_is_the_root_joint_only() {
    // As the root link's one joint it makes a floating base: here a free body (nq 7, nv 6).
    let free = ARM.replace("revolute", "floating");
    let robot = parse_urdf(&urdf(&free), "free.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!((robot.nq(), robot.dof()), (7, 6));
    assert_eq!(robot.floating.as_ref().map(|b| b.name.as_str()), Some("l1"));
    // Anywhere else it is an error at its type.
    let below = format!(
        "{ARM}\n<joint name=\"jf\" type=\"floating\">\n<parent link=\"l1\"/>\n<child link=\"l2\"/>\n</joint>\n<link name=\"l2\"/>"
    );
    let e = error(&urdf(&below));
    assert_eq!(e.key(), "joint[jf].type", "{e}");
    assert!(e.to_string().contains("root link"), "{e}");
    // Beside another joint of the root link, too.
    let beside = format!(
        "{ARM}\n<joint name=\"jf\" type=\"floating\">\n<parent link=\"base\"/>\n<child link=\"l2\"/>\n</joint>\n<link name=\"l2\"/>"
    );
    let e = error(&urdf(&beside));
    assert_eq!(e.key(), "joint[jf].type", "{e}");
    assert!(e.to_string().contains("only joint"), "{e}");
}

#[test]
fn a_missing_link_is_named_with_a_suggestion() {
    let e = error(&urdf(&ARM.replace("link=\"base\"", "link=\"bsae\"")));
    assert_eq!(at(&e), (4, "joint[j1].parent"));
    assert_eq!(
        e.kind,
        ModelErrorKind::UnknownLink {
            name: "bsae".into(),
            suggestion: Some("base".into())
        }
    );
}

#[test]
fn loops_second_parents_and_second_roots() {
    // base → l1, and a joint making l1 the child of a second joint.
    let second = format!(
        "{ARM}\n<joint name=\"j2\" type=\"fixed\">\n<parent link=\"base\"/>\n<child link=\"l1\"/>\n</joint>"
    );
    let e = error(&urdf(&second));
    assert_eq!(at(&e), (11, "joint[j2].child"));
    assert!(
        e.to_string().contains("already the child of joint `j1`"),
        "{e}"
    );
    // A cycle apart from the root: a → b → a.
    let cycle = format!(
        "{ARM}\n<link name=\"a\"/><link name=\"b\"/>\n<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>"
    );
    let e = error(&urdf(&cycle));
    assert!(e.to_string().contains("loop"), "{e}");
    assert!(e.line() == 10 || e.line() == 11, "{e}");
    // Two roots.
    let e = error(&urdf(&format!("{ARM}\n<link name=\"stray\"/>")));
    assert_eq!(at(&e), (9, "link[stray]"));
    assert!(e.to_string().contains("second root"), "{e}");
}

#[test]
fn bad_numbers_are_located_errors() {
    let with_origin = |o: &str| urdf(&ARM.replace("<axis", &format!("{o}\n<axis")));
    let e = error(&with_origin("<origin xyz=\"0 0 x\"/>"));
    assert_eq!(at(&e), (6, "joint[j1].origin.xyz"));
    assert!(matches!(e.kind, ModelErrorKind::NotFinite { .. }), "{e}");
    let e = error(&with_origin("<origin rpy=\"0 0\"/>"));
    assert_eq!(at(&e), (6, "joint[j1].origin.rpy"));
    assert!(matches!(e.kind, ModelErrorKind::WrongType { .. }), "{e}");
    for bad in ["nan", "inf", "1e99999", "0x10", ""] {
        let e = error(&urdf(
            &ARM.replace("<mass value=\"1\"/>", &format!("<mass value=\"{bad}\"/>")),
        ));
        assert_eq!(at(&e), (8, "link[l1].inertial.mass"), "{bad}: {e}");
    }
    let e = error(&urdf(
        &ARM.replace("<mass value=\"1\"/>", "<mass value=\"-2\"/>"),
    ));
    assert!(matches!(e.kind, ModelErrorKind::Negative { .. }), "{e}");
    let e = error(&urdf(&ARM.replace("<mass value=\"1\"/>", "")));
    assert_eq!(e.kind, ModelErrorKind::MissingKey { key: "mass".into() });
    let e = error(&urdf(&ARM.replace("ixy=\"0\"", "ixy=\"5\"")));
    assert_eq!(e.kind, ModelErrorKind::InertiaNotSemidefinite);
    let e = error(&urdf(&ARM.replace("0 0 1", "0 0 0")));
    assert_eq!(at(&e), (6, "joint[j1].axis.xyz"));
    let e = error(&urdf(
        &ARM.replace("<axis", "<dynamics damping=\"-1\"/>\n<axis"),
    ));
    assert!(matches!(e.kind, ModelErrorKind::Negative { .. }), "{e}");
}

#[test]
fn inertia_rules_are_the_robot_files() {
    // The rules of `denavit::model::validate`, as for a TOML file: a negative diagonal entry at
    // its attribute, a tensor no body has at the element.
    let e = error(&urdf(&ARM.replace("iyy=\"1\"", "iyy=\"-2\"")));
    assert_eq!(at(&e), (8, "link[l1].inertial.inertia.iyy"), "{e}");
    assert!(
        matches!(&e.kind, ModelErrorKind::Negative { what } if what == "inertia: yy = -2"),
        "{e}"
    );
    let e = error(&urdf(&ARM.replace("ixy=\"0\"", "ixy=\"3\"")));
    assert_eq!(at(&e), (8, "link[l1].inertial.inertia"), "{e}");
    assert!(
        matches!(e.kind, ModelErrorKind::InertiaNotSemidefinite),
        "{e}"
    );
}

#[test]
fn other_rules_of_the_format() {
    let twice = format!("{ARM}\n{}", ARM.replace("l1", "l2"));
    let e = error(&urdf(&twice));
    assert!(e.to_string().contains("a second joint named `j1`"), "{e}");
    let e = error(&urdf("<link name=\"l1\"/>\n<joint name=\"weld\" type=\"fixed\"><parent link=\"base\"/><child link=\"l1\"/></joint>"));
    assert!(e.to_string().contains("no moving joint"), "{e}");
    // Every error of the file is kept, in order.
    let two = urdf(
        &ARM.replace("0 0 1", "0 0 q")
            .replace("value=\"1\"", "value=\"m\""),
    );
    let e = error(&two);
    assert_eq!((e.line(), e.also.len()), (6, 1), "{e}");
}

#[test]
fn hostile_files_do_not_crash() {
    // Deep nesting inside an ignored element.
    let deep = urdf(&format!(
        "{ARM}\n<gazebo>{}{}</gazebo>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    ));
    let _ = parse_urdf(&deep, "deep.urdf", &UrdfOptions::default());
    // A chain of 2000 links, each written before its parent.
    let mut body = String::new();
    for i in (1..=2000).rev() {
        let parent = if i == 1 {
            "base".to_string()
        } else {
            format!("l{}", i - 1)
        };
        body += &format!("<link name=\"l{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n<joint name=\"j{i:04}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.1\" rpy=\"0.3 0 0\"/></joint>\n");
    }
    let robot = parse_urdf(&urdf(&body), "long.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(robot.dof(), 2000);
    assert!(robot
        .joints
        .iter()
        .enumerate()
        .all(|(i, j)| j.parent == i.checked_sub(1)));
    assert_eq!(robot.joint_names()[1999], "j2000");
}

#[test]
fn nesting_is_limited_before_the_xml_parser_sees_it() {
    let deep = urdf(&format!(
        "{ARM}\n<gazebo>\n{}{}</gazebo>",
        "<a>".repeat(300),
        "</a>".repeat(300)
    ));
    let e = error(&deep);
    assert_eq!(e.line(), 10);
    assert!(e.to_string().contains("nest more than 256"), "{e}");
    // Comments, CDATA and quoted `>` or `/>` do not count; self-closed elements do not nest.
    let fine = urdf(&format!(
        "{ARM}\n<!-- {} --><gazebo a=\"/>>\"><![CDATA[{}]]>{}</gazebo>",
        "<a>".repeat(300),
        "<b>".repeat(300),
        "<c/>".repeat(300)
    ));
    parse_urdf(&fine, "fine.urdf", &UrdfOptions::default()).unwrap();
}

/// ARM with joints j2 (below l1) and j3 (below l2), `mimic2` and `mimic3` written in them.
fn three(mimic2: &str, mimic3: &str) -> String {
    let joint = |k: usize, mimic: &str| {
        format!(
            "<joint name=\"j{k}\" type=\"revolute\">\n<parent link=\"l{}\"/>\n<child link=\"l{k}\"/>\n{mimic}\n<axis xyz=\"1 0 0\"/>\n</joint>\n<link name=\"l{k}\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>",
            k - 1
        )
    };
    urdf(&format!(
        "{ARM}\n{}\n{}",
        joint(2, mimic2),
        joint(3, mimic3)
    ))
}

#[test]
fn mimic_joints_follow_a_moving_joint() {
    // j3 follows j2, which follows j1: q3 = 3 (2 q1 + 0.5) − 1, and only j1 is a coordinate.
    let text = three(
        "<mimic joint=\"j1\" multiplier=\"2\" offset=\"0.5\"/>",
        "<mimic joint=\"j2\" multiplier=\"3\" offset=\"-1\"/>",
    );
    let robot = parse_urdf(&text, "ok.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(robot.joint_names(), ["j1"]);
    assert_eq!((robot.nq(), robot.dof()), (1, 1));
    let m = robot.joints[2].mimic.as_ref().expect("j3 is a mimic");
    assert_eq!(m.joint, 0);
    assert_eq!(
        (m.multiplier.to_string(), m.offset.to_string()),
        ("6".into(), "0.5".into())
    );
    // The multiplier defaults to 1 and the offset to 0.
    let text = three("<mimic joint=\"j1\"/>", "");
    let robot = parse_urdf(&text, "ok.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(robot.joint_names(), ["j1", "j3"]);
    let m = robot.joints[1].mimic.as_ref().expect("j2 is a mimic");
    assert_eq!(
        (m.multiplier.to_string(), m.offset.to_string()),
        ("1".into(), "0".into())
    );
}

#[test]
fn mimic_mistakes_are_located() {
    // j2's `<mimic>` is on line 12 (ARM is lines 3–8, j2 starts on line 9).
    let e = error(&three("<mimic joint=\"j0\"/>", ""));
    assert_eq!(at(&e), (12, "joint[j2].mimic.joint"), "{e}");
    assert!(e.to_string().contains("no joint is named `j0`"), "{e}");
    let e = error(&three("<mimic joint=\"j33\"/>", ""));
    assert!(e.to_string().contains("did you mean `j3`?"), "{e}");
    let e = error(&three("<mimic joint=\"j2\"/>", ""));
    assert!(e.to_string().contains("form a loop"), "{e}");
    let e = error(&three("<mimic joint=\"j3\"/>", "<mimic joint=\"j2\"/>"));
    assert!(e.to_string().contains("form a loop"), "{e}");
    let e = error(&three("<mimic multiplier=\"2\"/>", ""));
    assert_eq!(at(&e), (12, "joint[j2].mimic.joint"), "{e}");
    assert!(matches!(e.kind, ModelErrorKind::MissingKey { .. }), "{e}");
    let e = error(&three("<mimic joint=\"j1\" multiplier=\"two\"/>", ""));
    assert_eq!(at(&e), (12, "joint[j2].mimic.multiplier"), "{e}");
    let e = error(&three("<mimic joint=\"j1\" offset=\"1 2\"/>", ""));
    assert_eq!(at(&e), (12, "joint[j2].mimic.offset"), "{e}");
    // A fixed joint does not move: it cannot be followed (and its own `<mimic>` is ignored).
    let weld = three("", "").replace(
        "name=\"j1\" type=\"revolute\"",
        "name=\"j1\" type=\"fixed\"",
    );
    let e = error(&weld.replace(
        "<axis xyz=\"1 0 0\"/>\n</joint>\n<link name=\"l2\"",
        "<mimic joint=\"j1\"/>\n<axis xyz=\"1 0 0\"/>\n</joint>\n<link name=\"l2\"",
    ));
    assert!(e.to_string().contains("does not move (it is fixed)"), "{e}");
    let welded_mimic = weld.replace(
        "<axis xyz=\"0 0 1\"/>",
        "<mimic joint=\"j2\"/>\n<axis xyz=\"0 0 1\"/>",
    );
    let robot = parse_urdf(&welded_mimic, "ok.urdf", &UrdfOptions::default()).unwrap();
    assert_eq!(robot.joint_names(), ["j2", "j3"]);
}
