//! The `proctex` command.
fn main() {
    println!("proctex");
}
