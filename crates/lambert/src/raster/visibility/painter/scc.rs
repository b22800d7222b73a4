//! Cycle finding in the "must be drawn before" graph of the overlap detector: Tarjan's
//! strongly connected components (iterative), then one cycle in each component of two or
//! more triangles (the notes' cyclical overlap).

/// One cycle per strongly connected component (of two or more nodes) of the graph on `n`
/// nodes with `edges` (Tarjan's algorithm, iterative).
pub(super) fn cycles(n: usize, edges: &[(u32, u32)]) -> Vec<Vec<u32>> {
    if edges.is_empty() {
        return Vec::new();
    }
    // Adjacency in compressed rows.
    let mut start = vec![0u32; n + 1];
    for &(a, _) in edges {
        start[a as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut adj = vec![0u32; edges.len()];
    for &(a, b) in edges {
        adj[fill[a as usize] as usize] = b;
        fill[a as usize] += 1;
    }
    let out = |v: u32| &adj[start[v as usize] as usize..start[v as usize + 1] as usize];

    // Tarjan.
    const UNSEEN: u32 = u32::MAX;
    struct Walk {
        index: Vec<u32>,
        low: Vec<u32>,
        on_stack: Vec<bool>,
        stack: Vec<u32>,
        call: Vec<(u32, usize)>,
        next: u32,
    }
    impl Walk {
        fn enter(&mut self, v: u32) {
            self.index[v as usize] = self.next;
            self.low[v as usize] = self.next;
            self.next += 1;
            self.stack.push(v);
            self.on_stack[v as usize] = true;
            self.call.push((v, 0));
        }
    }
    let mut t = Walk {
        index: vec![UNSEEN; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        call: Vec::new(),
        next: 0,
    };
    let mut comp = vec![UNSEEN; n];
    let mut ncomp = 0u32;
    let mut sizes: Vec<u32> = Vec::new();
    for root in 0..n as u32 {
        if t.index[root as usize] != UNSEEN || out(root).is_empty() {
            continue;
        }
        t.enter(root);
        while let Some(&(v, e)) = t.call.last() {
            let succ = out(v);
            if e < succ.len() {
                if let Some(top) = t.call.last_mut() {
                    top.1 += 1;
                }
                let w = succ[e];
                if t.index[w as usize] == UNSEEN {
                    t.enter(w);
                } else if t.on_stack[w as usize] {
                    t.low[v as usize] = t.low[v as usize].min(t.index[w as usize]);
                }
            } else {
                t.call.pop();
                if let Some(&(u, _)) = t.call.last() {
                    t.low[u as usize] = t.low[u as usize].min(t.low[v as usize]);
                }
                if t.low[v as usize] == t.index[v as usize] {
                    let mut size = 0;
                    while let Some(w) = t.stack.pop() {
                        t.on_stack[w as usize] = false;
                        comp[w as usize] = ncomp;
                        size += 1;
                        if w == v {
                            break;
                        }
                    }
                    sizes.push(size);
                    ncomp += 1;
                }
            }
        }
    }

    // A cycle in each component: from its lowest node, follow edges inside the component
    // until a node repeats.
    let mut result = Vec::new();
    let mut seen_comp = vec![false; ncomp as usize];
    let mut pos = vec![UNSEEN; n];
    for s in 0..n as u32 {
        let c = comp[s as usize];
        if c == UNSEEN || sizes[c as usize] < 2 || seen_comp[c as usize] {
            continue;
        }
        seen_comp[c as usize] = true;
        let mut path = Vec::new();
        let mut v = s;
        while pos[v as usize] == UNSEEN {
            pos[v as usize] = path.len() as u32;
            path.push(v);
            // Every node of a component of two or more has a successor inside it.
            v = out(v).iter().copied().find(|&w| comp[w as usize] == c).unwrap_or(s);
        }
        let cycle = path[pos[v as usize] as usize..].to_vec();
        for &p in &path {
            pos[p as usize] = UNSEEN;
        }
        result.push(cycle);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tarjan_finds_a_cycle_and_ignores_a_dag() {
        assert!(cycles(4, &[(0, 1), (1, 2), (0, 2), (2, 3)]).is_empty());
        let c = cycles(5, &[(0, 1), (1, 2), (2, 0), (3, 4)]);
        assert_eq!(c, vec![vec![0, 1, 2]]);
        let c = cycles(3, &[(2, 1), (1, 2)]);
        assert_eq!(c, vec![vec![1, 2]]);
    }
}
