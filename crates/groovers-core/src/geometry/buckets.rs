//! A stable counting sort of (key, value) pairs whose keys are small integers (grid rows or
//! cells): the bake groups millions of items by cell, where a comparison sort costs n log n
//! and this costs n + keys.

/// The pairs grouped by key, stably: (offsets, values), where key k's values are
/// `values[offsets[k]..offsets[k + 1]]`, in the order the pairs gave them. `keys` bounds the
/// keys (every key is below it); `offsets` has `keys + 1` entries.
pub fn group_by_key<T: Copy>(keys: usize, pairs: &[(u32, T)]) -> (Vec<u32>, Vec<T>) {
    let mut offsets = vec![0u32; keys + 1];
    for &(k, _) in pairs {
        offsets[k as usize + 1] += 1;
    }
    for k in 1..offsets.len() {
        offsets[k] += offsets[k - 1];
    }
    let mut cursor = offsets.clone();
    let mut values = Vec::with_capacity(pairs.len());
    // Every slot is written exactly once below; filled with the first value until then.
    if let Some(&(_, first)) = pairs.first() {
        values.resize(pairs.len(), first);
    }
    for &(k, v) in pairs {
        values[cursor[k as usize] as usize] = v;
        cursor[k as usize] += 1;
    }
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
}
