// microkin's scene viewer: reads the GLB embedded in the page (base64), draws its
// triangles, lines and points with plain WebGL 2 in their materials' colours (flat shading
// by a headlight; vertex colours where a primitive has them), plays its first animation
// (translation, rotation and scale samplers: LINEAR, spherical LINEAR for rotations, STEP)
// and lists its named nodes. Orbit: left drag; pan: right or shift drag; zoom: wheel.
"use strict";

(function () {
  // ---- small column-major 4x4 matrix helpers ----
  function identity() {
    return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  }
  function multiply(a, b) {
    const out = new Array(16);
    for (let c = 0; c < 4; c++) {
      for (let r = 0; r < 4; r++) {
        let sum = 0;
        for (let k = 0; k < 4; k++) sum += a[k * 4 + r] * b[c * 4 + k];
        out[c * 4 + r] = sum;
      }
    }
    return out;
  }
  function fromTrs(t, q, s) {
    const [x, y, z, w] = q;
    const m = [
      1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0,
      2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0,
      2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0,
      t[0], t[1], t[2], 1,
    ];
    for (let c = 0; c < 3; c++) for (let r = 0; r < 3; r++) m[c * 4 + r] *= s[c];
    return m;
  }
  function transformPoint(m, p) {
    return [0, 1, 2].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
  }
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2);
    return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1,
      0, 0, (2 * far * near) / (near - far), 0];
  }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function normalise(a) {
    const n = Math.hypot(a[0], a[1], a[2]) || 1;
    return [a[0] / n, a[1] / n, a[2] / n];
  }
  function lookAt(eye, target, up) {
    const z = normalise(sub(eye, target));
    const x = normalise(cross(up, z));
    const y = cross(z, x);
    return [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
      -dot(x, eye), -dot(y, eye), -dot(z, eye), 1];
  }

  // ---- the GLB ----
  function decode(text) {
    const raw = atob(text.trim());
    const bytes = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
    return bytes;
  }
  function parseGlb(bytes) {
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    if (view.getUint32(0, true) !== 0x46546c67) throw new Error("not a GLB file");
    let offset = 12;
    let json = null;
    let bin = new Uint8Array(0);
    while (offset + 8 <= bytes.byteLength) {
      const length = view.getUint32(offset, true);
      const type = view.getUint32(offset + 4, true);
      const chunk = bytes.subarray(offset + 8, offset + 8 + length);
      if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(chunk));
      if (type === 0x004e4942) bin = chunk;
      offset += 8 + length;
    }
    if (!json) throw new Error("the GLB has no JSON chunk");
    return { gltf: json, bin };
  }
  const WIDTH = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
  const ARRAY = { 5121: Uint8Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array };
  function accessor(doc, index) {
    const a = doc.gltf.accessors[index];
    const v = doc.gltf.bufferViews[a.bufferView];
    const width = WIDTH[a.type];
    const Type = ARRAY[a.componentType];
    const start = doc.bin.byteOffset + (v.byteOffset || 0) + (a.byteOffset || 0);
    const bytes = doc.bin.buffer.slice(start, start + a.count * width * Type.BYTES_PER_ELEMENT);
    return { data: new Type(bytes), width, count: a.count, min: a.min, max: a.max };
  }

  // ---- animation sampling ----
  function slerp(a, b, u) {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const sign = d < 0 ? -1 : 1;
    d = Math.abs(d);
    let wa = 1 - u;
    let wb = u;
    if (d < 0.9995) {
      const theta = Math.acos(d);
      wa = Math.sin((1 - u) * theta) / Math.sin(theta);
      wb = Math.sin(u * theta) / Math.sin(theta);
    }
    const q = [0, 1, 2, 3].map((k) => wa * a[k] + sign * wb * b[k]);
    const n = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
    return q.map((x) => x / n);
  }
  function sample(channel, t) {
    const times = channel.input.data;
    const out = channel.output;
    const w = out.width;
    const at = (k) => Array.from(out.data.subarray(k * w, k * w + w));
    const last = times.length - 1;
    if (t <= times[0]) return at(0);
    if (t >= times[last]) return at(last);
    let lo = 0;
    let hi = last;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    if (channel.interpolation === "STEP") return at(lo);
    const u = (t - times[lo]) / (times[hi] - times[lo]);
    if (channel.path === "rotation") return slerp(at(lo), at(hi), u);
    const a = at(lo);
    const b = at(hi);
    return a.map((x, k) => x + u * (b[k] - x));
  }

  // ---- set-up ----
  const canvas = document.getElementById("view");
  const message = document.getElementById("message");
  function fail(text) {
    message.hidden = false;
    message.textContent = text;
  }
  const gl = canvas.getContext("webgl2", { antialias: true });
  if (!gl) {
    fail("This page needs WebGL 2, which this browser does not offer.");
    return;
  }
  const doc = parseGlb(decode(document.getElementById("scene").textContent));
  const gltf = doc.gltf;

  const VERTEX = `#version 300 es
    in vec3 position;
    in vec3 colour;
    uniform mat4 model, view, projection;
    uniform float pointSize;
    out vec3 viewPosition;
    out vec3 vertexColour;
    void main() {
      vec4 p = view * model * vec4(position, 1.0);
      viewPosition = p.xyz;
      vertexColour = colour;
      gl_PointSize = pointSize;
      gl_Position = projection * p;
    }`;
  const FRAGMENT = `#version 300 es
    precision highp float;
    in vec3 viewPosition;
    in vec3 vertexColour;
    uniform vec4 baseColour;
    uniform bool useVertexColour, lit;
    out vec4 fragment;
    void main() {
      vec3 c = useVertexColour ? vertexColour : baseColour.rgb;
      if (lit) {
        vec3 n = normalize(cross(dFdx(viewPosition), dFdy(viewPosition)));
        float light = abs(dot(n, normalize(-viewPosition)));
        c *= 0.3 + 0.7 * light;
      }
      fragment = vec4(pow(c, vec3(1.0 / 2.2)), 1.0);
    }`;
  function compile(type, source) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error(gl.getShaderInfoLog(shader));
    }
    return shader;
  }
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl.VERTEX_SHADER, VERTEX));
  gl.attachShader(program, compile(gl.FRAGMENT_SHADER, FRAGMENT));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
    throw new Error(gl.getProgramInfoLog(program));
  }
  const where = {};
  for (const name of ["model", "view", "projection", "pointSize", "baseColour",
    "useVertexColour", "lit"]) {
    where[name] = gl.getUniformLocation(program, name);
  }
  const positionAt = gl.getAttribLocation(program, "position");
  const colourAt = gl.getAttribLocation(program, "colour");

  // Every primitive uploaded once: a vertex array with its buffers.
  const meshes = (gltf.meshes || []).map((mesh) => mesh.primitives.map((p) => {
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const position = accessor(doc, p.attributes.POSITION);
    const upload = (where, values) => {
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, values.data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(where);
      gl.vertexAttribPointer(where, values.width, gl.FLOAT, false, 0, 0);
    };
    upload(positionAt, position);
    const colours = p.attributes.COLOR_0 !== undefined;
    if (colours) upload(colourAt, accessor(doc, p.attributes.COLOR_0));
    else gl.vertexAttrib3f(colourAt, 1, 1, 1);
    let count = position.count;
    let indexType = null;
    if (p.indices !== undefined) {
      const indices = accessor(doc, p.indices);
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices.data, gl.STATIC_DRAW);
      count = indices.count;
      indexType = indices.data instanceof Uint32Array ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
    }
    gl.bindVertexArray(null);
    const material = (gltf.materials || [])[p.material];
    const factor = material && material.pbrMetallicRoughness &&
      material.pbrMetallicRoughness.baseColorFactor;
    const mode = p.mode === undefined ? 4 : p.mode;
    return {
      vao, count, indexType, mode, colours,
      colour: factor || [0.8, 0.8, 0.8, 1],
      min: position.min, max: position.max,
    };
  }));

  // ---- nodes and their transforms at a time ----
  const nodes = (gltf.nodes || []).map((n) => ({
    name: n.name,
    mesh: n.mesh,
    children: n.children || [],
    matrix: n.matrix,
    t: n.translation || [0, 0, 0],
    r: n.rotation || [0, 0, 0, 1],
    s: n.scale || [1, 1, 1],
  }));
  const animation = (gltf.animations || [])[0];
  const channels = animation ? animation.channels.map((c) => {
    const s = animation.samplers[c.sampler];
    return {
      node: c.target.node,
      path: c.target.path,
      interpolation: s.interpolation || "LINEAR",
      input: accessor(doc, s.input),
      output: accessor(doc, s.output),
    };
  }) : [];
  const duration = channels.reduce((d, c) => Math.max(d, c.input.data[c.input.count - 1]), 0);
  const scene = gltf.scenes[gltf.scene || 0];

  function worldMatrices(time) {
    const local = nodes.map((n) => ({ t: n.t, r: n.r, s: n.s }));
    for (const c of channels) {
      const key = { translation: "t", rotation: "r", scale: "s" }[c.path];
      if (key) local[c.node][key] = sample(c, time);
    }
    const world = new Array(nodes.length);
    const visit = (index, parent) => {
      const n = nodes[index];
      const own = n.matrix ? n.matrix : fromTrs(local[index].t, local[index].r, local[index].s);
      world[index] = multiply(parent, own);
      for (const child of n.children) visit(child, world[index]);
    };
    for (const root of scene.nodes) visit(root, identity());
    return world;
  }

  // ---- camera: orbit about a target ----
  const camera = { yaw: 0.7, pitch: 0.45, distance: 1, target: [0, 0, 0] };
  function frameAll() {
    const world = worldMatrices(0);
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    nodes.forEach((n, i) => {
      if (n.mesh === undefined) return;
      for (const p of meshes[n.mesh]) {
        for (const corner of [0, 1, 2, 3, 4, 5, 6, 7]) {
          const q = [0, 1, 2].map((k) => ((corner >> k) & 1 ? p.max[k] : p.min[k]));
          const w = transformPoint(world[i], q);
          for (let k = 0; k < 3; k++) {
            lo[k] = Math.min(lo[k], w[k]);
            hi[k] = Math.max(hi[k], w[k]);
          }
        }
      }
    });
    if (!(lo[0] <= hi[0])) return;
    camera.target = [0, 1, 2].map((k) => 0.5 * (lo[k] + hi[k]));
    camera.distance = 1.6 * Math.max(Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]), 1e-6);
  }
  frameAll();
  function eye() {
    const c = Math.cos(camera.pitch);
    return [
      camera.target[0] + camera.distance * c * Math.sin(camera.yaw),
      camera.target[1] + camera.distance * Math.sin(camera.pitch),
      camera.target[2] + camera.distance * c * Math.cos(camera.yaw),
    ];
  }

  // ---- mouse ----
  let drag = null;
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const view = lookAt(eye(), camera.target, [0, 1, 0]);
      const right = [view[0], view[4], view[8]];
      const up = [view[1], view[5], view[9]];
      const k = camera.distance / canvas.clientHeight;
      camera.target = camera.target.map((x, i) => x - k * (dx * right[i] - dy * up[i]));
    } else {
      camera.yaw -= dx * 0.01;
      camera.pitch = Math.max(-1.55, Math.min(1.55, camera.pitch + dy * 0.01));
    }
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    camera.distance *= Math.exp(e.deltaY * 0.001);
  }, { passive: false });

  // ---- the node list ----
  let time = 0;
  const list = document.getElementById("nodes");
  nodes.forEach((n, i) => {
    if (!n.name || n.name === "microkin") return;
    const item = document.createElement("li");
    item.textContent = n.name;
    item.addEventListener("click", () => {
      camera.target = transformPoint(worldMatrices(time)[i], [0, 0, 0]);
    });
    list.appendChild(item);
  });

  // ---- animation controls ----
  const controls = document.getElementById("controls");
  const play = document.getElementById("play");
  const slider = document.getElementById("time");
  const clock = document.getElementById("clock");
  let playing = duration > 0;
  if (duration > 0) {
    controls.hidden = false;
    slider.max = String(duration);
    play.addEventListener("click", () => {
      playing = !playing;
      play.textContent = playing ? "pause" : "play";
    });
    slider.addEventListener("input", () => {
      time = Number(slider.value);
      playing = false;
      play.textContent = "play";
    });
  }

  // ---- drawing ----
  let frames = 0;
  let previous = null;
  function draw(now) {
    if (playing && previous !== null) time = (time + (now - previous) / 1000) % duration;
    previous = now;
    if (duration > 0) {
      slider.value = String(time);
      clock.textContent = time.toFixed(2) + " s";
    }
    const ratio = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(canvas.clientWidth * ratio));
    const height = Math.max(1, Math.round(canvas.clientHeight * ratio));
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
    }
    gl.viewport(0, 0, width, height);
    gl.clearColor(1, 1, 1, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(program);
    const d = camera.distance;
    gl.uniformMatrix4fv(where.projection, false, perspective(0.8, width / height, d / 100, d * 100));
    gl.uniformMatrix4fv(where.view, false, lookAt(eye(), camera.target, [0, 1, 0]));
    gl.uniform1f(where.pointSize, 3 * ratio);
    const world = worldMatrices(time);
    nodes.forEach((n, i) => {
      if (n.mesh === undefined) return;
      gl.uniformMatrix4fv(where.model, false, world[i]);
      for (const p of meshes[n.mesh]) {
        gl.uniform4fv(where.baseColour, p.colour);
        gl.uniform1i(where.useVertexColour, p.colours ? 1 : 0);
        gl.uniform1i(where.lit, p.mode >= 4 ? 1 : 0);
        gl.bindVertexArray(p.vao);
        if (p.indexType === null) gl.drawArrays(p.mode, 0, p.count);
        else gl.drawElements(p.mode, p.count, p.indexType, 0);
      }
    });
    gl.bindVertexArray(null);
    frames += 1;
    window.microkinFrames = frames;
    requestAnimationFrame(draw);
  }
  requestAnimationFrame(draw);
})();
