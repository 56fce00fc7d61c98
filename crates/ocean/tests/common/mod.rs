//! Helpers the ocean's integration tests share.

/// `count` points spread over a square of side `span` centred on the origin, in no order
/// (a golden-ratio sequence, so that neighbours in the list are far apart on the sea).
pub fn scattered(span: f64, count: usize) -> Vec<[f64; 2]> {
    (0..count)
        .map(|i| {
            let a = (i as f64 * 0.618_033_988_75).fract();
            let b = (i as f64 * 0.754_877_666_2).fract();
            [span * (a - 0.5), span * (b - 0.5)]
        })
        .collect()
}
