// STRAGEN robot viewer: draws a robot playing trajectories on a 2-D canvas. Every link
// pose is computed beforehand (in Rust) and embedded in the page; this script only
// projects and draws, so it needs no library and no network. One viewer per
// `<div class="sv">` on the page, each with its data in a `<script type="application/json"
// class="sv-data">`. Test hook: `window.stragenViewer` (the first viewer) and
// `window.stragenViewers` (all of them), see `api` below.
(function () {
  "use strict";

  // --- data -------------------------------------------------------------------------

  function base64Bytes(text) {
    const bin = atob(text);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new DataView(bytes.buffer);
  }

  // Little-endian f64s (the layout Rust writes, whatever the platform's own order).
  function base64F64(text) {
    const view = base64Bytes(text);
    const out = new Float64Array(view.byteLength / 8);
    for (let i = 0; i < out.length; i++) out[i] = view.getFloat64(8 * i, true);
    return out;
  }

  function base64U32(text) {
    const view = base64Bytes(text);
    const out = new Uint32Array(view.byteLength / 4);
    for (let i = 0; i < out.length; i++) out[i] = view.getUint32(4 * i, true);
    return out;
  }

  // --- vectors and poses ------------------------------------------------------------

  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }
  function norm(a) { return Math.sqrt(dot(a, a)); }
  function unit(a) { const n = norm(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 0]; }

  // Rotates v by the unit quaternion (x, y, z, w) stored at q[k..k+4].
  function rotate(q, k, v) {
    const x = q[k], y = q[k + 1], z = q[k + 2], w = q[k + 3];
    const tx = 2 * (y * v[2] - z * v[1]);
    const ty = 2 * (z * v[0] - x * v[2]);
    const tz = 2 * (x * v[1] - y * v[0]);
    return [
      v[0] + w * tx + (y * tz - z * ty),
      v[1] + w * ty + (z * tx - x * tz),
      v[2] + w * tz + (x * ty - y * tx),
    ];
  }

  // Applies the pose (px, py, pz, qx, qy, qz, qw) at p[k..k+7] to the point v.
  function apply(p, k, v) {
    const r = rotate(p, k + 3, v);
    return [r[0] + p[k], r[1] + p[k + 1], r[2] + p[k + 2]];
  }

  // --- shapes: convex pieces of faces, in the link's frame --------------------------

  // A piece is { center, faces: [[v, v, v, …]] }: its faces' outward side is the one
  // away from its centre, so no winding order has to be kept.
  function boxPieces(size) {
    const h = size.map((s) => s / 2);
    const v = [];
    for (let i = 0; i < 8; i++) {
      v.push([(i & 1 ? 1 : -1) * h[0], (i & 2 ? 1 : -1) * h[1], (i & 4 ? 1 : -1) * h[2]]);
    }
    const quads = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
    return [{ center: [0, 0, 0], faces: quads.map((q) => q.map((i) => v[i])) }];
  }

  function cylinderPieces(radius, length, segments) {
    const ring = (z) => {
      const out = [];
      for (let i = 0; i < segments; i++) {
        const a = (2 * Math.PI * i) / segments;
        out.push([radius * Math.cos(a), radius * Math.sin(a), z]);
      }
      return out;
    };
    const bottom = ring(-length / 2), top = ring(length / 2);
    const faces = [bottom, top];
    for (let i = 0; i < segments; i++) {
      const j = (i + 1) % segments;
      faces.push([bottom[i], bottom[j], top[j], top[i]]);
    }
    return [{ center: [0, 0, 0], faces }];
  }

  function spherePieces(radius, center) {
    const stacks = 8, slices = 14;
    const point = (i, j) => {
      const t = (Math.PI * i) / stacks, p = (2 * Math.PI * j) / slices;
      return add(center, [radius * Math.sin(t) * Math.cos(p), radius * Math.sin(t) * Math.sin(p), radius * Math.cos(t)]);
    };
    const faces = [];
    for (let i = 0; i < stacks; i++) {
      for (let j = 0; j < slices; j++) {
        const face = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
        faces.push(i === 0 ? [face[0], face[1], face[2]] : i === stacks - 1 ? [face[0], face[1], face[3]] : face);
      }
    }
    return [{ center, faces }];
  }

  // A triangle mesh: convex (a collision hull: faces oriented away from its centre) or
  // not (a visual mesh: faces oriented by their winding, drawn from both sides).
  function trimeshPiece(shape) {
    const v = shape.vertices, t = shape.triangles;
    const pts = [];
    for (let i = 0; i + 2 < v.length; i += 3) pts.push([v[i], v[i + 1], v[i + 2]]);
    const faces = [];
    for (let i = 0; i + 2 < t.length; i += 3) faces.push([pts[t[i]], pts[t[i + 1]], pts[t[i + 2]]]);
    let c = [0, 0, 0];
    for (const p of pts) c = add(c, p);
    return { center: scale(c, 1 / Math.max(1, pts.length)), faces, winding: !shape.convex };
  }

  function shapePieces(shape) {
    switch (shape.type) {
      case "trimesh": return [trimeshPiece(shape)];
      case "box": return boxPieces(shape.size);
      case "cylinder": return cylinderPieces(shape.radius, shape.length, 20);
      case "sphere": return spherePieces(shape.radius, [0, 0, 0]);
      case "capsule": return cylinderPieces(shape.radius, shape.length, 20)
        .concat(spherePieces(shape.radius, [0, 0, shape.length / 2]))
        .concat(spherePieces(shape.radius, [0, 0, -shape.length / 2]));
      default: return [];
    }
  }

  // Moves a piece from its shape's frame into the link's frame (the visual's origin).
  function placePiece(piece, origin) {
    return {
      center: apply(origin, 0, piece.center),
      faces: piece.faces.map((f) => f.map((v) => apply(origin, 0, v))),
      winding: piece.winding,
    };
  }

  const DEFAULT_RGBA = [0.72, 0.74, 0.78, 1];
  const COLLISION_RGBA = [0.93, 0.64, 0.3, 0.92];
  const CONTACT_RGBA = [0.86, 0.12, 0.12, 1];
  const IDENTITY = [0, 0, 0, 0, 0, 0, 1];
  const TIP_COLOURS = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"];
  const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

  // --- one viewer ---------------------------------------------------------------------

  function Viewer(root) {
    const data = JSON.parse(root.querySelector(".sv-data").textContent);
    const canvas = root.querySelector(".sv-canvas");
    const ctx = canvas.getContext("2d");
    const ui = {
      trajectory: root.querySelector(".sv-trajectory"),
      play: root.querySelector(".sv-play"),
      slider: root.querySelector(".sv-slider"),
      frame: root.querySelector(".sv-frame"),
      speed: root.querySelector(".sv-speed"),
      traces: root.querySelector(".sv-traces"),
      graph: root.querySelector(".sv-graph"),
      reset: root.querySelector(".sv-reset"),
      notes: root.querySelector(".sv-notes"),
      collision: root.querySelector(".sv-collision"),
      contact: root.querySelector(".sv-contact"),
    };
    const links = data.links;
    const linkIndex = new Map(links.map((l, i) => [l.name, i]));
    const L = links.length;
    const trajectories = data.trajectories.map((t) => ({
      name: t.name,
      frames: t.frames,
      times: t.times,
      nodes: t.nodes,
      graph: t.graph,
      contacts: t.contacts || null,
      poses: base64F64(t.poses),
    }));
    const graphs = (data.graphs || []).map((g) => ({
      name: g.name,
      layers: g.layers.map((l) => ({ name: l.name, points: base64F64(l.points) })),
      edges: base64U32(g.edges),
    }));
    // Each link's drawable pieces in its own frame, and its mesh frames (drawn as axes).
    const pieces = links.map((l) => l.shapes.flatMap((s) => shapePieces(s).map((p) => {
      const placed = placePiece(p, s.origin);
      placed.rgba = s.rgba || DEFAULT_RGBA;
      return placed;
    })));
    const meshFrames = links.map((l) => l.shapes.filter((s) => s.type === "mesh").map((s) => s.origin));
    // Each link's collision geometry (hulls and primitives as triangles, in its frame).
    const collisionPieces = links.map((l) => (l.collision || []).flatMap((s) => shapePieces(s).map((p) => {
      const placed = placePiece(p, s.origin || IDENTITY);
      placed.rgba = COLLISION_RGBA;
      return placed;
    })));
    const hasCollision = collisionPieces.some((p) => p.length > 0);
    let facesDrawn = 0;

    // The pairs in contact at frame f of trajectory t, and the links among them.
    function contactPairs(t, f) {
      return t.contacts && t.contacts[f] ? t.contacts[f] : [];
    }

    let current = 0; // trajectory
    let frame = 0;
    let playing = false;
    let clock = 0; // seconds into the trajectory while playing
    let last = null; // the previous animation timestamp
    let speed = 1;

    // Camera: orbit about `target` (z up, the URDF convention).
    const camera = { target: [0, 0, 0], distance: 1, yaw: -0.9, pitch: 0.45, fit: null };
    let ground = null;
    /** Map nodes drawn at most (a sample beyond it, evenly spread; the legend counts). */
    const MAX_NODES_DRAWN = 300;

    // Where link l's pose at frame f starts in a trajectory's `poses` (7 numbers a pose).
    function poseIndex(f, l) { return (f * L + l) * 7; }

    function fitCamera() {
      let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      for (const t of trajectories) {
        for (let f = 0; f < t.frames; f += Math.max(1, Math.floor(t.frames / 50))) {
          for (let l = 0; l < L; l++) {
            const k = poseIndex(f, l);
            for (let a = 0; a < 3; a++) {
              lo[a] = Math.min(lo[a], t.poses[k + a]);
              hi[a] = Math.max(hi[a], t.poses[k + a]);
            }
          }
        }
      }
      const radius = Math.max(norm(sub(hi, lo)) / 2, 0.02);
      // The ground: a grid of round spacing under the lowest point (or at z = 0, where
      // a robot's root usually stands), wide enough for the whole motion.
      const raw = radius / 6;
      const decade = Math.pow(10, Math.floor(Math.log10(raw)));
      const spacing = [1, 2, 5, 10].map((m) => m * decade).find((v) => v >= raw) || 10 * decade;
      const half = Math.ceil((1.3 * radius) / spacing) * spacing;
      const cx = Math.round((lo[0] + hi[0]) / 2 / spacing) * spacing;
      const cy = Math.round((lo[1] + hi[1]) / 2 / spacing) * spacing;
      ground = { z: Math.min(lo[2], 0), spacing, half, cx, cy };
      camera.target = scale(add(lo, hi), 0.5);
      camera.distance = 2.5 * radius;
      camera.yaw = -0.9;
      camera.pitch = 0.45;
      camera.fit = radius;
    }

    function basis() {
      const c = Math.cos(camera.pitch);
      const back = [c * Math.cos(camera.yaw), c * Math.sin(camera.yaw), Math.sin(camera.pitch)];
      const eye = add(camera.target, scale(back, camera.distance));
      const forward = scale(back, -1);
      let right = unit(cross(forward, [0, 0, 1]));
      if (norm(right) === 0) right = [1, 0, 0];
      const up = cross(right, forward);
      return { eye, forward, right, up };
    }

    function resize() {
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(200, Math.round(canvas.clientWidth * dpr));
      const h = Math.max(150, Math.round(canvas.clientHeight * dpr));
      if (canvas.width !== w || canvas.height !== h) {
        canvas.width = w;
        canvas.height = h;
      }
    }

    function rgb(c, shade) {
      const f = (x) => Math.round(255 * Math.min(1, x * shade));
      return `rgba(${f(c[0])},${f(c[1])},${f(c[2])},${c[3]})`;
    }

    function draw() {
      resize();
      const w = canvas.width, h = canvas.height;
      const cam = basis();
      const focal = (0.5 * h) / Math.tan((20 * Math.PI) / 180);
      const near = 1e-3 * camera.distance;
      const light = unit(add(add(scale(cam.forward, -1), scale(cam.up, 0.6)), scale(cam.right, -0.3)));
      const project = (p) => {
        const d = sub(p, cam.eye);
        const z = dot(d, cam.forward);
        return [w / 2 + (focal * dot(d, cam.right)) / z, h / 2 - (focal * dot(d, cam.up)) / z, z];
      };
      ctx.fillStyle = "#fbfbf8";
      ctx.fillRect(0, 0, w, h);
      const t = trajectories[current];
      const lw = Math.max(1, h / 600);

      // The ground grid and the world axes at the origin, behind everything.
      if (ground) {
        const g = ground;
        const line = (a, b) => {
          const pa = project(a), pb = project(b);
          if (pa[2] < near || pb[2] < near) return;
          ctx.moveTo(pa[0], pa[1]);
          ctx.lineTo(pb[0], pb[1]);
        };
        ctx.strokeStyle = "#c9c9c0";
        ctx.lineWidth = lw * 0.8;
        ctx.beginPath();
        for (let v = -g.half; v <= g.half + 1e-12; v += g.spacing) {
          line([g.cx + v, g.cy - g.half, g.z], [g.cx + v, g.cy + g.half, g.z]);
          line([g.cx - g.half, g.cy + v, g.z], [g.cx + g.half, g.cy + v, g.z]);
        }
        ctx.stroke();
        [[1, 0, 0, "#d62728"], [0, 1, 0, "#2ca02c"], [0, 0, 1, "#1f77b4"]].forEach(([x, y, z, c]) => {
          ctx.strokeStyle = c;
          ctx.lineWidth = 2.5 * lw;
          ctx.beginPath();
          line([0, 0, 0], [x * g.spacing, y * g.spacing, z * g.spacing]);
          ctx.stroke();
        });
      }

      // The map beneath the robot, light: edges, then nodes (a sample of them on a big
      // map), per layer.
      const graph = t.graph === null || t.graph === undefined ? null : graphs[t.graph];
      let nodesDrawn = 0, nodeCount = 0;
      if (graph && ui.graph.checked) {
        graph.layers.forEach((layer, li) => {
          const colour = TIP_COLOURS[li % TIP_COLOURS.length];
          const pts = layer.points;
          const screen = [];
          for (let i = 0; i < pts.length / 3; i++) screen.push(project([pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]]));
          ctx.globalAlpha = 0.2;
          ctx.strokeStyle = "#8a8a8a";
          ctx.lineWidth = lw * 0.6;
          ctx.beginPath();
          for (let e = 0; e < graph.edges.length; e += 2) {
            const a = screen[graph.edges[e]], b = screen[graph.edges[e + 1]];
            if (a[2] < near || b[2] < near) continue;
            ctx.moveTo(a[0], a[1]);
            ctx.lineTo(b[0], b[1]);
          }
          ctx.stroke();
          ctx.globalAlpha = 0.4;
          ctx.strokeStyle = colour;
          ctx.lineWidth = lw * 0.7;
          ctx.beginPath();
          const stride = Math.max(1, Math.ceil(screen.length / MAX_NODES_DRAWN));
          nodeCount = screen.length;
          nodesDrawn = 0;
          for (let i = 0; i < screen.length; i += stride) {
            const s = screen[i];
            nodesDrawn++;
            if (s[2] < near) continue;
            ctx.moveTo(s[0] + 1.5 * lw, s[1]);
            ctx.arc(s[0], s[1], 1.5 * lw, 0, 2 * Math.PI);
          }
          ctx.stroke();
        });
        ctx.globalAlpha = 1;
      }

      // The robot: every face, bone and mesh frame, far to near; the links in contact
      // at this frame in red.
      const items = [];
      const showCollision = hasCollision && ui.collision.checked;
      const drawnPieces = showCollision ? collisionPieces : pieces;
      const touching = new Set(contactPairs(t, frame).flat().map((n) => linkIndex.get(n)));
      for (let l = 0; l < L; l++) {
        const k = poseIndex(frame, l);
        for (const piece of drawnPieces[l]) {
          const centre = apply(t.poses, k, piece.center);
          const colour = touching.has(l) ? CONTACT_RGBA : piece.rgba;
          for (const face of piece.faces) {
            const world = face.map((v) => apply(t.poses, k, v));
            let n = unit(cross(sub(world[1], world[0]), sub(world[2], world[0])));
            const mid = scale(world.reduce(add, [0, 0, 0]), 1 / world.length);
            if (piece.winding) {
              if (dot(n, sub(mid, cam.eye)) > 0) n = scale(n, -1); // seen from behind
            } else {
              if (dot(n, sub(mid, centre)) < 0) n = scale(n, -1);
              if (dot(n, sub(mid, cam.eye)) >= 0) continue; // faces away
            }
            const screen = world.map(project);
            if (screen.some((s) => s[2] < near)) continue;
            const shade = 0.45 + 0.6 * Math.max(0, dot(n, light));
            items.push({ depth: dot(sub(mid, cam.eye), cam.forward), face: screen, fill: rgb(colour, shade) });
          }
        }
        const parent = links[l].parent;
        if (links[l].bone && parent !== null) {
          const a = project([t.poses[poseIndex(frame, parent)], t.poses[poseIndex(frame, parent) + 1], t.poses[poseIndex(frame, parent) + 2]]);
          const b = project([t.poses[k], t.poses[k + 1], t.poses[k + 2]]);
          if (a[2] > near && b[2] > near) {
            items.push({ depth: (a[2] + b[2]) / 2, line: [a, b], stroke: "#4a4a4a", width: 6 * lw });
            items.push({ depth: b[2] - 1e-9, dot: b, fill: "#222", radius: 4 * lw });
          }
        }
        for (const origin of showCollision ? [] : meshFrames[l]) {
          const o = apply(t.poses, k, apply(origin, 0, [0, 0, 0]));
          const size = 0.08 * (camera.fit || 0.1);
          [[1, 0, 0, "#d62728"], [0, 1, 0, "#2ca02c"], [0, 0, 1, "#1f77b4"]].forEach(([x, y, z, c]) => {
            const tip = apply(t.poses, k, apply(origin, 0, [x * size, y * size, z * size]));
            const a = project(o), b = project(tip);
            if (a[2] > near && b[2] > near) items.push({ depth: (a[2] + b[2]) / 2, line: [a, b], stroke: c, width: 2 * lw });
          });
        }
      }
      items.sort((a, b) => b.depth - a.depth);
      facesDrawn = items.filter((it) => it.face).length;
      ctx.lineJoin = "round";
      for (const it of items) {
        if (it.face) {
          ctx.beginPath();
          ctx.moveTo(it.face[0][0], it.face[0][1]);
          for (let i = 1; i < it.face.length; i++) ctx.lineTo(it.face[i][0], it.face[i][1]);
          ctx.closePath();
          ctx.fillStyle = it.fill;
          ctx.strokeStyle = it.fill;
          ctx.lineWidth = 0.6;
          ctx.fill();
          ctx.stroke();
        } else if (it.dot) {
          ctx.beginPath();
          ctx.arc(it.dot[0], it.dot[1], it.radius, 0, 2 * Math.PI);
          ctx.fillStyle = it.fill;
          ctx.fill();
        } else {
          ctx.beginPath();
          ctx.lineCap = "round";
          ctx.moveTo(it.line[0][0], it.line[0][1]);
          ctx.lineTo(it.line[1][0], it.line[1][1]);
          ctx.strokeStyle = it.stroke;
          ctx.lineWidth = it.width;
          ctx.stroke();
        }
      }

      // The tips' traces over the whole trajectory, solid up to this frame.
      data.tips.forEach((l, ti) => {
        const colour = TIP_COLOURS[ti % TIP_COLOURS.length];
        if (ui.traces.checked) {
          for (const [from, to, alpha, dash] of [[0, t.frames, 0.45, [5 * lw, 4 * lw]], [0, frame + 1, 0.95, []]]) {
            ctx.globalAlpha = alpha;
            ctx.setLineDash(dash);
            ctx.strokeStyle = colour;
            ctx.lineWidth = 1.5 * lw;
            ctx.beginPath();
            let open = false;
            for (let f = from; f < to; f++) {
              const k = poseIndex(f, l);
              const s = project([t.poses[k], t.poses[k + 1], t.poses[k + 2]]);
              if (s[2] < near) { open = false; continue; }
              if (open) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]);
              open = true;
            }
            ctx.stroke();
          }
          ctx.setLineDash([]);
          ctx.globalAlpha = 1;
        }
        const k = poseIndex(frame, l);
        const s = project([t.poses[k], t.poses[k + 1], t.poses[k + 2]]);
        if (s[2] > near) {
          ctx.fillStyle = colour;
          ctx.beginPath();
          ctx.arc(s[0], s[1], 3.5 * lw, 0, 2 * Math.PI);
          ctx.fill();
        }
      });

      // The node this frame is at, on top.
      if (graph && ui.graph.checked && t.nodes) {
        const node = t.nodes[frame];
        if (node !== null && node !== undefined) {
          graph.layers.forEach((layer, li) => {
            const p = layer.points;
            const s = project([p[3 * node], p[3 * node + 1], p[3 * node + 2]]);
            if (s[2] < near) return;
            ctx.strokeStyle = "#111";
            ctx.fillStyle = TIP_COLOURS[li % TIP_COLOURS.length];
            ctx.lineWidth = 1.5 * lw;
            ctx.beginPath();
            ctx.arc(s[0], s[1], 5 * lw, 0, 2 * Math.PI);
            ctx.fill();
            ctx.stroke();
          });
        }
      }
      // Legend: the tips' colours, and what the map's marks are.
      ctx.font = `${Math.round(12 * lw)}px system-ui, sans-serif`;
      ctx.textBaseline = "middle";
      let y = 14 * lw;
      data.tips.forEach((l, ti) => {
        ctx.fillStyle = TIP_COLOURS[ti % TIP_COLOURS.length];
        ctx.beginPath();
        ctx.arc(14 * lw, y, 4 * lw, 0, 2 * Math.PI);
        ctx.fill();
        ctx.fillStyle = "#333";
        ctx.fillText(links[l].name, 24 * lw, y);
        y += 16 * lw;
      });
      ctx.fillStyle = "#555";
      if (graph && ui.graph.checked) {
        const shown = nodesDrawn < nodeCount ? `○ ${nodesDrawn} of ${nodeCount} nodes (one in ${Math.ceil(nodeCount / MAX_NODES_DRAWN)})` : `○ ${nodeCount} nodes`;
        ctx.fillText(`map ${graph.name}: ${shown} at ${graph.layers.map((x) => x.name).join(", ")}, ● the current node`, 10 * lw, y + 4 * lw);
        y += 16 * lw;
      }
      if (ground) {
        const g = ground.spacing;
        const size = g >= 1 ? `${g} m` : g >= 0.01 ? `${Math.round(g * 100 * 1e6) / 1e6} cm` : `${Math.round(g * 1000 * 1e6) / 1e6} mm`;
        ctx.fillText(`ground grid: ${size} squares at z = ${ground.z.toFixed(3)} m; axes x, y, z (red, green, blue) at the origin`, 10 * lw, y + 4 * lw);
      }
      updateLabels();
    }

    function updateLabels() {
      const t = trajectories[current];
      let text = `frame ${frame + 1} / ${t.frames}`;
      if (t.times) text += ` · t = ${t.times[frame].toFixed(3)} s of ${t.times[t.frames - 1].toFixed(3)} s`;
      if (t.nodes && t.nodes[frame] !== null && t.nodes[frame] !== undefined) text += ` · node ${t.nodes[frame]}`;
      ui.frame.textContent = text;
      const pairs = contactPairs(t, frame);
      ui.contact.textContent = pairs.length
        ? `contact: ${pairs.slice(0, 3).map((p) => p.join(" × ")).join(", ")}${pairs.length > 3 ? ` and ${pairs.length - 3} more` : ""}`
        : "";
      ui.slider.max = String(t.frames - 1);
      ui.slider.value = String(frame);
      ui.play.textContent = playing ? "❚❚ Pause" : "▶ Play";
    }

    function seek(k) {
      const t = trajectories[current];
      frame = Math.max(0, Math.min(t.frames - 1, Math.floor(Number(k) || 0)));
      clock = t.times ? t.times[frame] : frame / 30;
      draw();
      return frame;
    }

    function tick(now) {
      if (!playing) return;
      const t = trajectories[current];
      if (last !== null) clock += ((now - last) / 1000) * speed;
      last = now;
      let k;
      if (t.times) {
        k = frame;
        while (k + 1 < t.frames && t.times[k + 1] <= clock) k++;
      } else {
        k = Math.floor(clock * 30);
      }
      if (k >= t.frames - 1) {
        frame = t.frames - 1;
        playing = false;
      } else {
        frame = k;
      }
      draw();
      if (playing) requestAnimationFrame(tick);
    }

    function play() {
      const t = trajectories[current];
      if (frame >= t.frames - 1) seek(0);
      if (playing) return;
      playing = true;
      last = null;
      updateLabels();
      requestAnimationFrame(tick);
    }

    function pause() {
      playing = false;
      updateLabels();
    }

    function select(i) {
      current = Math.max(0, Math.min(trajectories.length - 1, Math.floor(Number(i) || 0)));
      ui.trajectory.value = String(current);
      pause();
      seek(0);
      return current;
    }

    // --- controls -----------------------------------------------------------------------

    trajectories.forEach((t, i) => {
      const option = document.createElement("option");
      option.value = String(i);
      option.textContent = `${t.name} (${t.frames} frames${t.times ? `, ${t.times[t.frames - 1].toFixed(2)} s` : ""})`;
      ui.trajectory.appendChild(option);
    });
    SPEEDS.forEach((s) => {
      const option = document.createElement("option");
      option.value = String(s);
      option.textContent = `${s}×`;
      if (s === 1) option.selected = true;
      ui.speed.appendChild(option);
    });
    for (const note of data.notes) {
      const li = document.createElement("li");
      li.textContent = note;
      ui.notes.appendChild(li);
    }
    ui.trajectory.addEventListener("change", () => select(ui.trajectory.value));
    ui.play.addEventListener("click", () => (playing ? pause() : play()));
    ui.slider.addEventListener("input", () => {
      const k = ui.slider.value; // (pausing redraws the labels, the slider among them)
      pause();
      seek(k);
    });
    ui.speed.addEventListener("change", () => { speed = Number(ui.speed.value); });
    ui.traces.addEventListener("change", draw);
    ui.graph.addEventListener("change", draw);
    ui.collision.checked = Boolean(data.collisionShown);
    ui.collision.addEventListener("change", draw);
    if (!hasCollision) ui.collision.parentElement.style.display = "none";
    ui.reset.addEventListener("click", () => { fitCamera(); draw(); });
    if (!graphs.length) ui.graph.parentElement.style.display = "none";

    let drag = null;
    canvas.addEventListener("contextmenu", (e) => e.preventDefault());
    canvas.addEventListener("pointerdown", (e) => {
      drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
      canvas.setPointerCapture(e.pointerId);
      canvas.focus();
    });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX;
      drag.y = e.clientY;
      if (drag.pan) {
        const cam = basis();
        const perPixel = (2 * camera.distance * Math.tan((20 * Math.PI) / 180)) / canvas.clientHeight;
        camera.target = add(camera.target, add(scale(cam.right, -dx * perPixel), scale(cam.up, dy * perPixel)));
      } else {
        camera.yaw -= dx * 0.01;
        camera.pitch = Math.max(-1.55, Math.min(1.55, camera.pitch + dy * 0.01));
      }
      draw();
    });
    canvas.addEventListener("pointerup", () => { drag = null; });
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      camera.distance *= Math.exp(0.001 * e.deltaY);
      draw();
    }, { passive: false });
    root.addEventListener("pointerdown", () => { active = api; });
    root.addEventListener("focusin", () => { active = api; });
    window.addEventListener("resize", draw);

    const api = {
      /** Shows frame k (0-based, clamped) of the current trajectory; returns it. */
      seek,
      /** The number of frames of the current trajectory. */
      frameCount: () => trajectories[current].frames,
      /** The current frame (0-based). */
      frame: () => frame,
      /** The world position (m) of link `name`'s origin at the current frame, or null
       *  for a link the view does not carry (it carries the drawn links and the tips). */
      collisionShown: () => hasCollision && ui.collision.checked,
      showCollision: (on) => { ui.collision.checked = Boolean(on); draw(); return hasCollision && ui.collision.checked; },
      contacts: () => contactPairs(trajectories[current], frame),
      contactFrames: () => {
        const t = trajectories[current];
        const out = [];
        for (let f = 0; f < t.frames; f++) if (contactPairs(t, f).length) out.push(f);
        return out;
      },
      facesDrawn: () => facesDrawn,
      /** The ground grid: its height (m), square size (m) and half-width (m). */
      ground: () => ground && { z: ground.z, spacing: ground.spacing, half: ground.half },
      linkPosition: (name) => {
        const l = linkIndex.get(name);
        if (l === undefined) return null;
        const t = trajectories[current];
        const k = poseIndex(frame, l);
        return [t.poses[k], t.poses[k + 1], t.poses[k + 2]];
      },
      /** The names of the links the view carries, and of its tips. */
      links: () => links.map((l) => l.name),
      tips: () => data.tips.map((l) => links[l].name),
      /** The trajectories' names; the current one's index; choose one. */
      trajectories: () => trajectories.map((t) => t.name),
      current: () => current,
      select,
      /** Playback. */
      play,
      pause,
      isPlaying: () => playing,
      /** Redraws (after a resize, say). */
      draw,
    };
    fitCamera();
    select(0);
    return api;
  }

  let active = null;
  document.addEventListener("keydown", (e) => {
    const tag = (e.target && e.target.tagName) || "";
    if (!active || ["INPUT", "SELECT", "TEXTAREA", "BUTTON"].includes(tag)) return;
    const v = active;
    if (e.key === " ") { v.isPlaying() ? v.pause() : v.play(); }
    else if (e.key === "ArrowRight") { v.pause(); v.seek(v.frame() + (e.shiftKey ? 10 : 1)); }
    else if (e.key === "ArrowLeft") { v.pause(); v.seek(v.frame() - (e.shiftKey ? 10 : 1)); }
    else if (e.key === "Home") { v.pause(); v.seek(0); }
    else if (e.key === "End") { v.pause(); v.seek(v.frameCount() - 1); }
    else return;
    e.preventDefault();
  });

  function start() {
    window.stragenViewers = Array.from(document.querySelectorAll(".sv")).map((root) => Viewer(root));
    window.stragenViewer = window.stragenViewers[0] || null;
    active = window.stragenViewer;
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
