//! FNV-1a, 64 bits (Fowler, Noll, Vo; the parameters of
//! <http://www.isthe.com/chongo/tech/comp/fnv/>): the checksum of serialized FMU
//! states. Written here because no checksum crate is a dependency, and it is five
//! lines. It is not a cryptographic hash (a state is not a secret, nor is it
//! signed): it catches damage. Each step `h = (h ^ byte) * prime` is a bijection of
//! `h` (xor with a byte, times an odd number modulo 2^64), so two inputs of one
//! length that differ in a single byte (any single-bit flip) always hash apart.

const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a-64 over the concatenation of `parts`.
pub fn fnv1a64(parts: &[&[u8]]) -> u64 {
    let mut h = OFFSET_BASIS;
    for part in parts {
        for &b in *part {
            h = (h ^ b as u64).wrapping_mul(PRIME);
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_of_the_reference() {
        // from the FNV reference test vectors
        assert_eq!(fnv1a64(&[b""]), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(&[b"a"]), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(&[b"foobar"]), 0x85944171f73967e8);
        assert_eq!(fnv1a64(&[b"foo", b"bar"]), fnv1a64(&[b"foobar"]));
    }

    #[test]
    fn every_single_bit_flip_changes_it() {
        let data: Vec<u8> = (0..300u32).map(|i| (i * 37 % 251) as u8).collect();
        let h = fnv1a64(&[&data]);
        for bit in 0..data.len() * 8 {
            let mut d = data.clone();
            d[bit / 8] ^= 1 << (bit % 8);
            assert_ne!(fnv1a64(&[&d]), h, "bit {bit}");
        }
    }
}
