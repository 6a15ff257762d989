format: tangle-ring-roadmap
version: 1
frame: card
notes: ["grown by hand"]
vertex_count: 0
edge_count: 0
vertices: []
edges: []
end: true
