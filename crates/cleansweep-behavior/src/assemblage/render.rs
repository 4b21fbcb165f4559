//! An assemblage drawn as an indented tree (`cleansweep show`) and in Graphviz's dot (the paper's Figure 3).

use super::*;

impl Assemblage {
    fn label(&self, id: NodeId) -> String {
        let base = match &self.nodes[id] {
            Node::Schema { spec, params, .. } => {
                let ps: Vec<String> = spec
                    .params
                    .iter()
                    .zip(params)
                    .map(|(p, v)| format!("{}: {}", p.name, p.show(*v)))
                    .collect();
                if ps.is_empty() {
                    spec.name.to_string()
                } else {
                    format!("{}({})", spec.name, ps.join(", "))
                }
            }
            Node::Coordinator { op, .. } => match self.caps.get(id).copied().flatten() {
                Some(c) => format!("@{}(max_speed: {c})", op.name()),
                None => format!("@{}", op.name()),
            },
        };
        match &self.names[id] {
            Some(n) => format!("{n} = {base}"),
            None => base,
        }
    }

    /// The graph as an indented tree (shared nodes are printed where they occur each time).
    pub fn tree(&self) -> String {
        let mut out = String::new();
        self.tree_into(self.root, 0, "", &mut out);
        out
    }

    fn tree_into(&self, id: NodeId, depth: usize, prefix: &str, out: &mut String) {
        out.push_str(&"  ".repeat(depth));
        out.push_str(prefix);
        out.push_str(&self.label(id));
        out.push('\n');
        match &self.nodes[id] {
            Node::Schema { inputs, .. } => {
                for &i in inputs {
                    self.tree_into(i, depth + 1, "", out);
                }
            }
            Node::Coordinator { op, members } => {
                for (k, m) in members.iter().enumerate() {
                    let mut p = String::new();
                    if let Operator::Fsa(f) = op {
                        let names: Vec<&str> = f
                            .states
                            .iter()
                            .filter(|s| s.member == k)
                            .map(|s| s.name.as_str())
                            .collect();
                        if !names.is_empty() {
                            p = format!(
                                "[state {}{}] ",
                                names.join(", "),
                                if f.states[f.start].member == k {
                                    ", start"
                                } else {
                                    ""
                                }
                            );
                        }
                    }
                    if let Operator::Activation(n) = op {
                        let names: Vec<&str> = n
                            .modules
                            .iter()
                            .filter(|s| s.member == k)
                            .map(|s| s.name.as_str())
                            .collect();
                        if !names.is_empty() {
                            p = format!("[module {}] ", names.join(", "));
                        }
                    }
                    if m.gain != 1.0 {
                        p.push_str(&format!("{}* ", m.gain));
                    }
                    self.tree_into(m.node, depth + 1, &p, out);
                }
                if let Operator::Activation(n) = op {
                    for line in self.activation_lines(n) {
                        out.push_str(&"  ".repeat(depth + 1));
                        out.push_str(&line);
                        out.push('\n');
                    }
                }
                if let Operator::Fsa(f) = op {
                    for t in &f.transitions {
                        out.push_str(&"  ".repeat(depth + 1));
                        out.push_str(&format!(
                            "{} -> {} when {}\n",
                            f.states[t.from].name,
                            f.states[t.to].name,
                            self.show_cond(&t.when)
                        ));
                    }
                }
            }
        }
    }

    /// The graph in Graphviz's dot language, drawn like the paper's Figure 3: coordinators as boxes,
    /// schemas as ellipses (perceptual ones dashed), member edges labelled with their gains, and for
    /// an FSA its states and transitions in a cluster.
    pub fn to_dot(&self) -> String {
        let mut out = String::from("digraph assemblage {\n  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=11];\n  edge [fontname=\"Helvetica\", fontsize=9];\n");
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![self.root];
        let esc = |s: &str| s.replace('\\', "\\\\").replace('"', "\\\"");
        while let Some(id) = stack.pop() {
            if seen[id] {
                continue;
            }
            seen[id] = true;
            let name = self.names[id].clone();
            match &self.nodes[id] {
                Node::Schema {
                    spec,
                    params,
                    inputs,
                } => {
                    let ps: Vec<String> = spec
                        .params
                        .iter()
                        .zip(params)
                        .filter(|(p, v)| **v != p.default)
                        .map(|(p, v)| format!("{}: {}", p.name, p.show(*v)))
                        .collect();
                    let mut label = match &name {
                        Some(n) => format!("{n}\\n{}", spec.name),
                        None => spec.name.to_string(),
                    };
                    if !ps.is_empty() {
                        label.push_str(&format!("\\n{}", ps.join(", ")));
                    }
                    let style = if spec.output.is_some() {
                        ", style=dashed"
                    } else {
                        ""
                    };
                    out.push_str(&format!(
                        "  n{id} [label=\"{}\", shape=ellipse{style}];\n",
                        esc(&label)
                    ));
                    for &i in inputs {
                        out.push_str(&format!(
                            "  n{id} -> n{i} [style=dashed, label=\"embeds\"];\n"
                        ));
                        stack.push(i);
                    }
                }
                Node::Coordinator { op, members } => {
                    let cap = self
                        .caps
                        .get(id)
                        .copied()
                        .flatten()
                        .map_or(String::new(), |c| format!(" (max_speed {c})"));
                    let label = match &name {
                        Some(n) => format!("{n}\\n@{}{cap}", op.name()),
                        None => format!("@{}{cap}", op.name()),
                    };
                    out.push_str(&format!(
                        "  n{id} [label=\"{}\", shape=box, style=rounded];\n",
                        esc(&label)
                    ));
                    for m in members {
                        let gain = if m.gain != 1.0 {
                            format!(" [label=\"{}\"]", m.gain)
                        } else {
                            String::new()
                        };
                        out.push_str(&format!("  n{id} -> n{}{gain};\n", m.node));
                        stack.push(m.node);
                    }
                    if let Operator::Activation(n) = op {
                        out.push_str(&format!("  subgraph cluster_{id} {{\n    label=\"{} modules\";\n    style=dotted;\n", esc(&name.clone().unwrap_or_else(|| "activation".into()))));
                        for (k, line) in self.activation_lines(n).iter().enumerate() {
                            out.push_str(&format!(
                                "    m{id}_{k} [label=\"{}\", shape=note];\n",
                                esc(line)
                            ));
                        }
                        out.push_str("  }\n");
                        for (k, md) in n.modules.iter().enumerate() {
                            out.push_str(&format!(
                                "  m{id}_{k} -> n{} [style=dotted, arrowhead=none];\n",
                                members[md.member].node
                            ));
                        }
                    }
                    if let Operator::Fsa(f) = op {
                        out.push_str(&format!("  subgraph cluster_{id} {{\n    label=\"{} states\";\n    style=dotted;\n", esc(&name.clone().unwrap_or_else(|| "fsa".into()))));
                        for (k, st) in f.states.iter().enumerate() {
                            let shape = if k == f.start {
                                "doublecircle"
                            } else {
                                "circle"
                            };
                            out.push_str(&format!(
                                "    s{id}_{k} [label=\"{}\", shape={shape}];\n",
                                esc(&st.name)
                            ));
                        }
                        for t in &f.transitions {
                            out.push_str(&format!(
                                "    s{id}_{} -> s{id}_{} [label=\"{}\"];\n",
                                t.from,
                                t.to,
                                esc(&self.show_cond(&t.when))
                            ));
                        }
                        out.push_str("  }\n");
                        for (k, st) in f.states.iter().enumerate() {
                            out.push_str(&format!(
                                "  s{id}_{k} -> n{} [style=dotted, arrowhead=none];\n",
                                members[st.member].node
                            ));
                        }
                    }
                }
            }
        }
        out.push_str("}\n");
        out
    }

    /// An activation network's modules and goals, one line each, as the language writes them.
    fn activation_lines(&self, n: &Activation) -> Vec<String> {
        let show = |k: &usize| self.show_proposition(&n.propositions[*k]);
        let mut lines: Vec<String> = n
            .modules
            .iter()
            .map(|m| {
                let mut l = format!("module {}", m.name);
                if !m.pre.is_empty() {
                    let pre: Vec<String> = m.pre.iter().map(show).collect();
                    l.push_str(&format!(" when {}", pre.join(" and ")));
                }
                if !m.adds.is_empty() {
                    let adds: Vec<String> = m.adds.iter().map(show).collect();
                    l.push_str(&format!(" adds {}", adds.join(", ")));
                }
                l
            })
            .collect();
        for g in &n.goals {
            lines.push(format!("goal {}", show(g)));
        }
        lines
    }

    pub fn show_proposition(&self, p: &Proposition) -> String {
        match p {
            Proposition::Sensed(c) => self.show_cond(c),
            Proposition::Goal(g) => g.clone(),
        }
    }

    pub fn show_cond(&self, c: &Condition) -> String {
        let name = |id: NodeId| self.names[id].clone().unwrap_or_else(|| self.label(id));
        match c {
            Condition::Percept(id) => name(*id),
            Condition::Compare(id, op, v) => format!("{} {} {}", name(*id), op.symbol(), v),
            Condition::Not(a) => format!("not {}", self.show_cond(a)),
            Condition::And(a, b) => format!("({} and {})", self.show_cond(a), self.show_cond(b)),
            Condition::Or(a, b) => format!("({} or {})", self.show_cond(a), self.show_cond(b)),
        }
    }
}
