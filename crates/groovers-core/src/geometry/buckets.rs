//! A stable counting sort of (key, value) pairs whose keys are small integers (grid rows or
//! cells): the bake groups millions of items by cell, where a comparison sort costs n log n
//! and this costs n + keys.

use rayon::prelude::*;

/// Below this many pairs one thread groups them: splitting costs more than it saves.
const PARALLEL_PAIRS: usize = 1 << 16;

/// The pairs grouped by key, stably: (offsets, values), where key k's values are
/// `values[offsets[k]..offsets[k + 1]]`, in the order the pairs gave them. `keys` bounds the
/// keys (every key is below it); `offsets` has `keys + 1` entries.
///
/// Large inputs are grouped on all threads: the keys are split into ranges holding about as
/// many pairs each, and each thread reads every pair and places those of its range in its own
/// part of `values`. The reads are sequential and the writes (random, the costly part) are
/// shared out; every range scans the pairs in order, so the result is the one-thread result.
pub fn group_by_key<T: Copy + Send + Sync>(keys: usize, pairs: &[(u32, T)]) -> (Vec<u32>, Vec<T>) {
    let mut offsets = vec![0u32; keys + 1];
    for &(k, _) in pairs {
        offsets[k as usize + 1] += 1;
    }
    for k in 1..offsets.len() {
        offsets[k] += offsets[k - 1];
    }
    let Some(&(_, first)) = pairs.first() else {
        return (offsets, Vec::new());
    };
    // Every slot is written exactly once below; filled with the first value until then.
    let mut values = vec![first; pairs.len()];
    let parts = if pairs.len() < PARALLEL_PAIRS {
        1
    } else {
        rayon::current_num_threads().clamp(1, keys.max(1))
    };
    // Key ranges [bounds[p], bounds[p + 1]) of about equal shares of the pairs.
    let mut bounds = vec![0usize];
    for p in 1..parts {
        let share = (pairs.len() * p / parts) as u32;
        let at = offsets
            .partition_point(|&o| o < share)
            .saturating_sub(1)
            .min(keys);
        bounds.push(at.max(*bounds.last().unwrap()));
    }
    bounds.push(keys);
    // Each range's slice of `values`, and its own cursors.
    let mut pieces = Vec::with_capacity(parts);
    let mut rest = &mut values[..];
    for w in bounds.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let len = (offsets[hi] - offsets[lo]) as usize;
        let (mine, r) = std::mem::take(&mut rest).split_at_mut(len);
        pieces.push((lo, hi, mine));
        rest = r;
    }
    pieces.into_par_iter().for_each(|(lo, hi, mine)| {
        let base = offsets[lo];
        let mut cursor: Vec<u32> = offsets[lo..hi].iter().map(|&o| o - base).collect();
        for &(k, v) in pairs {
            let k = k as usize;
            if (lo..hi).contains(&k) {
                let c = &mut cursor[k - lo];
                mine[*c as usize] = v;
                *c += 1;
            }
        }
    });
    (offsets, values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_stably_as_a_stable_sort_by_key() {
        let pairs: Vec<(u32, u32)> = (0..1000u32).map(|i| ((i * 7919) % 13, i)).collect();
        let (offsets, values) = group_by_key(13, &pairs);
        let mut sorted = pairs.clone();
        sorted.sort_by_key(|&(k, _)| k);
        assert_eq!(values, sorted.iter().map(|&(_, v)| v).collect::<Vec<_>>());
        for k in 0..13 {
            let of_k = &values[offsets[k] as usize..offsets[k + 1] as usize];
            assert!(of_k.iter().all(|&v| (v * 7919) % 13 == k as u32));
        }
        assert_eq!(group_by_key::<u32>(3, &[]), (vec![0; 4], vec![]));
    }

    #[test]
    fn large_inputs_group_alike_on_any_number_of_threads() {
        // Past PARALLEL_PAIRS, with skewed keys (many on a few, none on most).
        let pairs: Vec<(u32, u32)> = (0..300_000u32)
            .map(|i| (if i % 3 == 0 { 7 } else { (i * 7919) % 5000 }, i))
            .collect();
        let mut sorted = pairs.clone();
        sorted.sort_by_key(|&(k, _)| k);
        let expected: Vec<u32> = sorted.iter().map(|&(_, v)| v).collect();
        for threads in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (offsets, values) = pool.install(|| group_by_key(5000, &pairs));
            assert_eq!(values, expected, "{threads} threads");
            assert_eq!(offsets[5000] as usize, pairs.len());
            let sevens = pairs.iter().filter(|&&(k, _)| k == 7).count();
            assert_eq!((offsets[8] - offsets[7]) as usize, sevens);
            assert!(sevens >= 100_000);
        }
    }
}
