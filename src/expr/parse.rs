//! The parser for the text grammar of DESIGN.md: `+ - * / ^` (and `**`), parentheses, numbers
//! (integers, decimals, `p/q`), symbols, `sin cos tan sqrt atan atan2 sign` and `pi`.
//!
//! `-x^2` is `-(x^2)` and `^` groups to the right, as in SymPy. Exponents must be numbers.

use super::node::{Expr, Func, Node};
use super::rational::{Rational, MAX_DECIMAL_DIGITS};

/// A parse error: the byte offset in the input and what went wrong there.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message} at column {}", .offset + 1)]
pub struct ParseError {
    pub offset: usize,
    pub message: String,
}

impl ParseError {
    /// "the expression `TEXT` does not parse: MESSAGE", with a long text cut to its first
    /// characters (a hostile file's 100 000-character expression is not echoed whole).
    pub fn describe(&self, text: &str) -> String {
        format!(
            "the expression `{}` does not parse: {}",
            excerpt(text),
            self.message
        )
    }
}

/// At most 60 characters of `text`, with `…` where it was cut.
pub fn excerpt(text: &str) -> std::borrow::Cow<'_, str> {
    const MAX: usize = 60;
    match text.char_indices().nth(MAX) {
        None => text.into(),
        Some((at, _)) => format!("{}…", &text[..at]).into(),
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Rational),
    Ident(String),
    Op(char),
    Pow,
    End,
}

struct Lexer<'a> {
    src: &'a str,
    toks: Vec<(Tok, usize)>,
}

impl<'a> Lexer<'a> {
    fn run(src: &'a str) -> Result<Vec<(Tok, usize)>, ParseError> {
        let mut lx = Lexer {
            src,
            toks: Vec::new(),
        };
        let b = src.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let c = b[i] as char;
            if c.is_ascii_whitespace() {
                i += 1;
            } else if c.is_ascii_digit()
                || (c == '.' && b.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
            {
                let start = i;
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                    i += 1;
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    let mut j = i + 1;
                    if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                        j += 1;
                    }
                    if j < b.len() && b[j].is_ascii_digit() {
                        i = j;
                        while i < b.len() && b[i].is_ascii_digit() {
                            i += 1;
                        }
                    }
                }
                let text = &lx.src[start..i];
                let r = Rational::parse_decimal(text).ok_or_else(|| ParseError {
                    offset: start,
                    message: format!(
                        "malformed number `{}`, or its exponent beyond ±{MAX_DECIMAL_DIGITS}",
                        excerpt(text)
                    ),
                })?;
                lx.toks.push((Tok::Num(r), start));
            } else if c.is_ascii_alphabetic() || c == '_' {
                let start = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                lx.toks
                    .push((Tok::Ident(lx.src[start..i].to_string()), start));
            } else if c == '*' && b.get(i + 1) == Some(&b'*') {
                lx.toks.push((Tok::Pow, i));
                i += 2;
            } else if c == '^' {
                lx.toks.push((Tok::Pow, i));
                i += 1;
            } else if "+-*/(),".contains(c) {
                lx.toks.push((Tok::Op(c), i));
                i += 1;
            } else {
                let ch = src[i..].chars().next().unwrap_or(c);
                return Err(ParseError {
                    offset: i,
                    message: format!("unexpected character `{ch}`"),
                });
            }
        }
        lx.toks.push((Tok::End, src.len()));
        Ok(lx.toks)
    }
}

/// Larger exponents are refused: expanding them would take unbounded time and memory.
pub const MAX_EXPONENT: i64 = 1024;

/// Deeper nesting (parentheses, function calls, signs, exponents) is refused: the parser and
/// every later pass over the expression recurse, and a hostile file must not overflow the stack.
pub const MAX_NESTING: usize = 200;

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    /// How many `unary` calls are open: every recursive path of the grammar passes through it.
    depth: usize,
}

/// Parses an expression of the text grammar.
pub fn parse(src: &str) -> Result<Expr, ParseError> {
    let toks = Lexer::run(src)?;
    let mut p = Parser {
        toks,
        pos: 0,
        depth: 0,
    };
    if p.peek() == &Tok::End {
        return Err(ParseError {
            offset: 0,
            message: "empty expression".into(),
        });
    }
    let e = p.expr()?;
    match p.peek() {
        Tok::End => Ok(e),
        _ => Err(p.error("unexpected token")),
    }
}

impl Parser {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }
    fn offset(&self) -> usize {
        self.toks[self.pos].1
    }
    fn bump(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }
    fn error(&self, what: &str) -> ParseError {
        let found = match self.peek() {
            Tok::End => "end of input".to_string(),
            Tok::Num(r) => format!("`{r}`"),
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Op(c) => format!("`{c}`"),
            Tok::Pow => "`^`".to_string(),
        };
        ParseError {
            offset: self.offset(),
            message: format!("{what}: found {found}"),
        }
    }
    fn expect(&mut self, c: char) -> Result<(), ParseError> {
        if self.peek() == &Tok::Op(c) {
            self.bump();
            Ok(())
        } else {
            Err(self.error(&format!("expected `{c}`")))
        }
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut acc = self.term()?;
        loop {
            match self.peek() {
                Tok::Op('+') => {
                    self.bump();
                    acc += self.term()?;
                }
                Tok::Op('-') => {
                    self.bump();
                    acc -= self.term()?;
                }
                _ => return Ok(acc),
            }
        }
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut acc = self.unary()?;
        loop {
            match self.peek() {
                Tok::Op('*') => {
                    self.bump();
                    acc *= self.unary()?;
                }
                Tok::Op('/') => {
                    self.bump();
                    let at = self.offset();
                    let d = self.unary()?;
                    if d.is_zero() {
                        return Err(ParseError {
                            offset: at,
                            message: "division by zero".into(),
                        });
                    }
                    acc = acc / d;
                }
                _ => return Ok(acc),
            }
        }
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        if self.depth >= MAX_NESTING {
            return Err(ParseError {
                offset: self.offset(),
                message: format!("expression nested too deeply (at most {MAX_NESTING} levels)"),
            });
        }
        self.depth += 1;
        let e = self.unary_inner();
        self.depth -= 1;
        e
    }

    fn unary_inner(&mut self) -> Result<Expr, ParseError> {
        match self.peek() {
            Tok::Op('-') => {
                self.bump();
                Ok(-self.unary()?)
            }
            Tok::Op('+') => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.atom()?;
        if self.peek() != &Tok::Pow {
            return Ok(base);
        }
        self.bump();
        let at = self.offset();
        let exp = self.unary()?;
        match exp.as_num() {
            Some(r) => {
                if let Some(message) = power_refused(base, &r) {
                    return Err(ParseError {
                        offset: at,
                        message,
                    });
                }
                if base.is_zero() && r.is_negative() {
                    return Err(ParseError {
                        offset: at,
                        message: "division by zero".into(),
                    });
                }
                Ok(base.pow(r))
            }
            None => Err(ParseError {
                offset: at,
                message: "an exponent must be a number".into(),
            }),
        }
    }

    fn atom(&mut self) -> Result<Expr, ParseError> {
        let at = self.offset();
        match self.bump() {
            Tok::Num(r) => Ok(Expr::num(r)),
            Tok::Op('(') => {
                let e = self.expr()?;
                self.expect(')')?;
                Ok(e)
            }
            Tok::Ident(name) => {
                if self.peek() != &Tok::Op('(') {
                    return Ok(if name == "pi" {
                        Expr::pi()
                    } else {
                        Expr::sym(&name)
                    });
                }
                self.bump();
                let mut args = vec![self.expr()?];
                while self.peek() == &Tok::Op(',') {
                    self.bump();
                    args.push(self.expr()?);
                }
                self.expect(')')?;
                if name == "sqrt" {
                    return match args.len() {
                        1 => Ok(args[0].sqrt()),
                        n => Err(ParseError {
                            offset: at,
                            message: format!("sqrt takes 1 argument, got {n}"),
                        }),
                    };
                }
                let f = Func::from_name(&name).ok_or_else(|| ParseError {
                    offset: at,
                    message: format!("unknown function `{name}`"),
                })?;
                if args.len() != f.arity() {
                    return Err(ParseError {
                        offset: at,
                        message: format!(
                            "{name} takes {} argument(s), got {}",
                            f.arity(),
                            args.len()
                        ),
                    });
                }
                Ok(Expr::apply(f, &args))
            }
            _ => {
                self.pos -= 1;
                Err(self.error("expected a number, a symbol or `(`"))
            }
        }
    }
}

/// Why `base^r` is refused, if it is: a written exponent beyond [`MAX_EXPONENT`]; a power of a
/// product whose exponents multiply beyond it (`(x^1024)^1024`, whose expansion would never
/// end); or an exact number (the base, a product's coefficient or a numeric factor) whose power
/// would have more than [`MAX_DECIMAL_DIGITS`] digits. Each check costs what the base's text
/// does, so nested powers cannot build numbers of unbounded size.
fn power_refused(base: Expr, r: &Rational) -> Option<String> {
    let limit = Rational::int(MAX_EXPONENT);
    if r.abs() > limit {
        return Some(format!("exponent too large (at most {MAX_EXPONENT})"));
    }
    let too_many_digits = || {
        Some(format!(
            "the power is too large to compute exactly (over {MAX_DECIMAL_DIGITS} digits)"
        ))
    };
    let digits_of_power = |b: &Rational, k: &Rational| b.decimal_size() * k.to_f64().abs();
    match &*base.node() {
        Node::Num(b) if digits_of_power(b, r) > MAX_DECIMAL_DIGITS as f64 => too_many_digits(),
        // A product is distributed over only by an integer power (`build::push_factor`).
        Node::Mul(c, fs) if r.is_integer() => {
            if digits_of_power(c, r) > MAX_DECIMAL_DIGITS as f64 {
                return too_many_digits();
            }
            for (b, k) in fs.iter() {
                let k = k.mul(r);
                if k.abs() > limit {
                    return Some(format!(
                        "exponent too large: the power raises a factor to {k} (at most {MAX_EXPONENT})"
                    ));
                }
                if let Node::Num(b) = &*b.node() {
                    if digits_of_power(b, &k) > MAX_DECIMAL_DIGITS as f64 {
                        return too_many_digits();
                    }
                }
            }
            None
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_printed_text() {
        for s in [
            "l2*m2*cos(theta2)",
            "I2 + l2^2*m2",
            "-g*l2*m2*sin(theta2)",
            "x/(2*y)",
            "atan2(y, x)",
            "sqrt(x)",
        ] {
            assert_eq!(parse(s).unwrap().to_string(), s);
        }
    }

    #[test]
    fn precedence_matches_sympy() {
        let x = Expr::sym("x");
        assert_eq!(parse("-x^2").unwrap(), -(x.powi(2)));
        assert_eq!(parse("2^3^2").unwrap(), Expr::int(512));
        assert_eq!(parse("x**2").unwrap(), x.powi(2));
        assert_eq!(parse("1/2*x").unwrap(), x.scale(&Rational::new(1, 2)));
        assert_eq!(parse("sin(pi/2)").unwrap(), Expr::one());
        assert_eq!(parse("0.25").unwrap(), Expr::num(Rational::new(1, 4)));
    }

    #[test]
    fn errors_say_where() {
        let e = parse("l2 + * 3").unwrap_err();
        assert_eq!(e.offset, 5);
        assert!(e.message.contains("expected a number"), "{e}");
        assert_eq!(
            parse("foo(1)").unwrap_err().message,
            "unknown function `foo`"
        );
        assert_eq!(parse("(x").unwrap_err().offset, 2);
        assert_eq!(
            parse("x^y").unwrap_err().message,
            "an exponent must be a number"
        );
        assert_eq!(parse("x $").unwrap_err().offset, 2);
        assert_eq!(parse("").unwrap_err().message, "empty expression");
        assert_eq!(parse("1/0").unwrap_err().message, "division by zero");
        assert_eq!(
            parse("2^99999999").unwrap_err().message,
            "exponent too large (at most 1024)"
        );
        assert!(parse("44e-2324201")
            .unwrap_err()
            .message
            .contains("exponent beyond"));
        assert!(parse("(10^900)^1000")
            .unwrap_err()
            .message
            .contains("too large"));
        // Nested powers cannot build numbers or exponents of unbounded size (fuzz findings of
        // stop 27: a product's coefficient raised again took seconds).
        for (text, says) in [
            ("(125e26^21*x)^402", "digits"),
            ("((sqrt(2)*x)^1000)^1000", "digits"),
            ("(x^1024)^1024", "raises a factor to 1048576"),
            ("((a+b)^600*c)^2", "raises a factor to 1200"),
        ] {
            let err = parse(text).unwrap_err();
            assert!(err.message.contains(says), "{text}: {}", err.message);
            assert_eq!(err.offset, text.rfind('^').unwrap() + 1, "{text}");
        }
        assert_eq!(parse("9^1024").unwrap(), Expr::int(9).powi(1024));
        assert_eq!(
            parse("(3*x^2)^512").unwrap(),
            Expr::int(3).powi(512) * Expr::sym("x").powi(1024)
        );
        assert_eq!(
            parse("2^1000").unwrap(),
            Expr::int(2).pow(Rational::int(1000))
        );
        assert_eq!(parse("1.5e-3").unwrap(), Expr::num(Rational::new(3, 2000)));
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep =
            |open: &str, close: &str, n: usize| format!("{}x{}", open.repeat(n), close.repeat(n));
        let ok = deep("(", ")", MAX_NESTING - 1);
        assert_eq!(parse(&ok).unwrap(), Expr::sym("x"));
        for src in [
            deep("(", ")", 100_000),
            deep("-", "", 100_000),
            deep("sin(", ")", 100_000),
            deep("2^", "", 100_000),
            deep("+(", ")", 100_000),
        ] {
            let e = parse(&src).unwrap_err();
            assert!(e.message.contains("nested too deeply"), "{e}");
            assert!(e.offset > 0 && e.offset < src.len(), "{}", e.offset);
            let described = e.describe(&src);
            assert!(described.chars().count() < 200, "{described}");
        }
    }
}
