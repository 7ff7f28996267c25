//! Binary <-> Gray coding and gene decoding (thesis 6.2.2.3: "each variable coded in Gray coding",
//! 20 bits per variable, concatenated to form the chromosome).
//!
//! Bits are stored most-significant first. A gene of `n` bits holding the Gray code `g` decodes to
//! the integer `k = gray_to_binary(g)` and then linearly onto `[lo, hi]`:
//! `x = lo + (hi - lo) * k / (2^n - 1)`, with both ends exact: `k = 0` (all-zero bits) gives `lo`,
//! `k = 2^n - 1` (all-one *binary* value, i.e. the Gray code `100...0`) gives `hi`. This is the
//! Sheffield GA toolbox's `bs2rv` with Gray coding (Chipperfield and Fleming 1995, which the
//! thesis cites for its GA): Gray -> binary, then linear scaling of the integer over the range.
//! So "all ones" means the all-ones binary value; an all-ones *Gray* string is `k = 0b1010...`,
//! which lies strictly inside the range.

/// Binary to reflected Gray code.
pub fn binary_to_gray(b: u64) -> u64 {
    b ^ (b >> 1)
}

/// Reflected Gray code to binary (prefix XOR).
pub fn gray_to_binary(g: u64) -> u64 {
    let mut b = g;
    let mut s = 1;
    while s < 64 {
        b ^= b >> s;
        s <<= 1;
    }
    b
}

/// Bits (most significant first, at most 64) to an integer.
pub fn bits_to_u64(bits: &[bool]) -> u64 {
    debug_assert!(bits.len() <= 64);
    bits.iter().fold(0u64, |acc, &b| (acc << 1) | b as u64)
}

/// Integer to `n` bits, most significant first.
pub fn u64_to_bits(v: u64, n: usize) -> Vec<bool> {
    (0..n).rev().map(|i| (v >> i) & 1 == 1).collect()
}

/// Largest integer an `n`-bit gene holds, `2^n - 1`.
pub fn max_code(n: usize) -> u64 {
    if n >= 64 {
        u64::MAX
    } else {
        (1u64 << n) - 1
    }
}

/// Decode one Gray-coded gene onto `[lo, hi]`: `lo + (hi - lo) * k / (2^n - 1)` where `k` is the
/// binary value of the Gray code. `k = 0` returns `lo` and `k = 2^n - 1` returns `hi` exactly
/// (the formula alone could miss `hi` by one ulp through rounding). Note that in Gray code the
/// all-ones gene is *not* `k = 2^n - 1` (that is `100...0`); all-zero bits are `k = 0`.
pub fn decode_gene(bits: &[bool], lo: f64, hi: f64) -> f64 {
    let n = bits.len();
    let k = gray_to_binary(bits_to_u64(bits));
    decode_integer(k, n, lo, hi)
}

/// Decode a plain binary (not Gray) integer `k` of an `n`-bit gene onto `[lo, hi]` (exact ends).
pub fn decode_integer(k: u64, n: usize, lo: f64, hi: f64) -> f64 {
    let m = max_code(n);
    if k == 0 {
        lo
    } else if k >= m {
        hi
    } else {
        lo + (hi - lo) * (k as f64 / m as f64)
    }
}

/// Encode `x` as the `n`-bit Gray gene whose decoded value is nearest to `x` (clamped to the range).
pub fn encode_gene(x: f64, lo: f64, hi: f64, n: usize) -> Vec<bool> {
    let m = max_code(n);
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    let k = (t * m as f64).round() as u64;
    u64_to_bits(binary_to_gray(k.min(m)), n)
}

/// Decode a whole chromosome of `bounds.len()` concatenated genes of `bits_per_var` bits each.
pub fn decode_chromosome(chrom: &[bool], bounds: &[(f64, f64)], bits_per_var: usize) -> Vec<f64> {
    debug_assert_eq!(chrom.len(), bounds.len() * bits_per_var);
    bounds
        .iter()
        .enumerate()
        .map(|(i, &(lo, hi))| decode_gene(&chrom[i * bits_per_var..(i + 1) * bits_per_var], lo, hi))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gray_round_trips_and_adjacent_codes_differ_by_one_bit() {
        for b in 0..(1u64 << 16) {
            let g = binary_to_gray(b);
            assert_eq!(gray_to_binary(g), b);
            if b > 0 {
                assert_eq!((g ^ binary_to_gray(b - 1)).count_ones(), 1, "b = {b}");
            }
        }
        for &b in &[u64::MAX, 1 << 63, 0xDEAD_BEEF_CAFE_F00D, (1 << 20) - 1] {
            assert_eq!(gray_to_binary(binary_to_gray(b)), b);
            assert_eq!(binary_to_gray(gray_to_binary(b)), b);
        }
        // Known 3-bit sequence.
        let seq: Vec<u64> = (0..8).map(binary_to_gray).collect();
        assert_eq!(seq, vec![0b000, 0b001, 0b011, 0b010, 0b110, 0b111, 0b101, 0b100]);
    }

    #[test]
    fn bits_round_trip() {
        for v in [0u64, 1, 5, 0xFFFFF, 0x8_0000, 123_456] {
            assert_eq!(bits_to_u64(&u64_to_bits(v, 20)), v);
        }
        assert_eq!(u64_to_bits(0b101, 3), vec![true, false, true]);
    }

    #[test]
    fn decoding_is_exact_at_both_ends_and_linear_between() {
        let n = 20;
        let m = (1u64 << 20) - 1;
        // The thesis's K ranges (6.2.2.4), chosen because several are not exactly representable.
        let ranges = [
            (0.0005, 0.05),
            (100.0, 250.0),
            (0.1, 0.99),
            (-1.0, 0.0),
            (0.0, 60.0),
            (70.0, 150.0),
            (3.0, 6.0),
            (1.0, 3.0),
        ];
        for &(lo, hi) in &ranges {
            // all-zero bits -> lo exactly
            assert_eq!(decode_gene(&vec![false; n], lo, hi), lo);
            // the Gray code of 2^20-1 (binary 1000..0) -> hi exactly
            let top = u64_to_bits(binary_to_gray(m), n);
            assert!(top[0]);
            assert!(top[1..].iter().all(|b| !b));
            assert_eq!(decode_gene(&top, lo, hi), hi);
            // linear in between
            for k in [1u64, 2, 1000, m / 2, m - 1] {
                let bits = u64_to_bits(binary_to_gray(k), n);
                let x = decode_gene(&bits, lo, hi);
                let want = lo + (hi - lo) * k as f64 / m as f64;
                assert!((x - want).abs() <= 1e-12 * (hi - lo), "{lo} {hi} {k}");
                assert!(x > lo && x < hi);
                // encode inverts decode
                assert_eq!(encode_gene(x, lo, hi, n), bits);
            }
            // all-ones bits is Gray for k = 0b1010...: decodes strictly inside the range
            let ones = decode_gene(&vec![true; n], lo, hi);
            let k1 = gray_to_binary(m);
            assert_eq!(ones, decode_integer(k1, n, lo, hi));
        }
        // steps of one code are (hi - lo) / (2^20 - 1)
        let step = decode_integer(1, n, 0.0, 1.0);
        assert_eq!(step, 1.0 / m as f64);
    }

    #[test]
    fn chromosome_decodes_gene_by_gene() {
        let bounds = [(0.0, 1.0), (-5.0, 5.0)];
        let mut chrom = encode_gene(0.25, 0.0, 1.0, 20);
        chrom.extend(encode_gene(5.0, -5.0, 5.0, 20));
        let x = decode_chromosome(&chrom, &bounds, 20);
        assert!((x[0] - 0.25).abs() < 1e-6);
        assert_eq!(x[1], 5.0);
    }
}
