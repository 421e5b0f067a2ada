//! Rust identifiers from the names robot files use.

/// A name in CamelCase as a Rust identifier (`wrist_3_link` → `Wrist3Link`, `pr_arm` → `PrArm`,
/// `FL_FOOT` → `FlFoot`): words split at every character that is not an ASCII letter or digit,
/// each capitalised (a word written in capitals gets the rest of its letters in lower case, as
/// Rust names acronyms), and
/// `prefix` put first when the result does not start with a letter (it is empty or starts
/// with a digit).
pub fn camel_case(name: &str, prefix: &str) -> String {
    let mut out = String::new();
    for word in name
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
    {
        let shouting = !word.chars().any(|c| c.is_ascii_lowercase());
        let mut chars = word.chars();
        if let Some(first) = chars.next() {
            out.push(first.to_ascii_uppercase());
            if shouting {
                out.extend(chars.map(|c| c.to_ascii_lowercase()));
            } else {
                out.extend(chars);
            }
        }
    }
    if !out.starts_with(|c: char| c.is_ascii_alphabetic()) {
        out.insert_str(0, prefix);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::camel_case;

    #[test]
    fn names_in_camel_case() {
        assert_eq!(camel_case("wrist_3_link", "L"), "Wrist3Link");
        assert_eq!(camel_case("FL_LOWER_LEG", "L"), "FlLowerLeg");
        assert_eq!(camel_case("myLink-2", "L"), "MyLink2");
        assert_eq!(camel_case("3dof", "Robot"), "Robot3dof");
    }
}
