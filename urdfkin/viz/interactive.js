/* urdfkin interactive page: joint sliders and the product-of-exponentials forward kinematics of the
 * chain, computed here as urdfkin's Chain.fk / Chain.link_poses / Chain.jacobian(q, "space") compute
 * it (tutorial Eq. 10.3 and App. C):
 *
 *   θ_i = multiplier_i q[index_i] + offset_i,   P_i = exp(ξ̄_1 θ_1) … exp(ξ̄_i θ_i),
 *   T(q) = P_m M,   link i: P_i link_homes[i],   J[:, index_i] += multiplier_i Ad(P_{i-1}) ξ̄_i.
 *
 * The chain comes from the JSON block #urdfkin-data (written by urdfkin.viz.interactive); the Meshcat
 * nodes are moved with the viewer's own set_transform commands.  Matrices are flat row-major arrays of
 * 16 doubles.  No network, no other script; the page's Content-Security-Policy allows this script by
 * its hash only.  Test contract: #urdfkin-state holds {"q", "T", "J", "w"} as JSON after every change.
 */
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("urdfkin-data").textContent);
  var n = D.n, m = D.m;
  var ZERO_ROTATION = 1e-9;      // |ω| below this: a prismatic joint (as urdfkin.chain)
  var SINGULAR_RTOL = 1e-12;     // singular values below this fraction of the largest count as 0 (urdfkin.dexterity)
  var HASH_DELAY_MS = 150;       // the URL fragment is rewritten this long after the last slider move
  var CAMERA_MARGIN = 1.15;      // the robot's bounding box fills at most 1 / margin of the view
  var $ = function (id) { return document.getElementById(id); };

  // ------------------------------------------------------------------ 4×4 and twist algebra
  function flat(rows) { var a = []; rows.forEach(function (r) { a.push.apply(a, r); }); return a; }
  function eye() { return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]; }
  function mul(A, B) {
    var C = new Array(16);
    for (var r = 0; r < 4; r++) {
      for (var c = 0; c < 4; c++) {
        C[4 * r + c] = A[4 * r] * B[c] + A[4 * r + 1] * B[4 + c] + A[4 * r + 2] * B[8 + c] + A[4 * r + 3] * B[12 + c];
      }
    }
    return C;
  }
  function rows(T, nr, nc) {
    var out = [];
    for (var r = 0; r < nr; r++) out.push(T.slice(nc * r, nc * r + nc));
    return out;
  }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

  // exp(ξ θ) for a unit twist ξ = (ω, v) (MLS Prop. 2.9), as Chain._factor_exps:
  //   R = I + sin θ [ω]× + (1 − cos θ) [ω]×²,  t = (I − R)(ω × v) + ω ωᵀv θ;   ω = 0: R = I, t = v θ.
  function expTwist(xi, theta) {
    var w = xi.slice(0, 3), v = xi.slice(3, 6);
    if (Math.sqrt(dot(w, w)) < ZERO_ROTATION) {
      return [1, 0, 0, v[0] * theta, 0, 1, 0, v[1] * theta, 0, 0, 1, v[2] * theta, 0, 0, 0, 1];
    }
    var W = [0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0];
    var W2 = new Array(9);
    for (var r = 0; r < 3; r++) {
      for (var c = 0; c < 3; c++) W2[3 * r + c] = W[3 * r] * W[c] + W[3 * r + 1] * W[3 + c] + W[3 * r + 2] * W[6 + c];
    }
    var s = Math.sin(theta), h = Math.sin(0.5 * theta), vers = 2.0 * h * h;
    var R = new Array(9);
    for (var k = 0; k < 9; k++) R[k] = (k % 4 === 0 ? 1 : 0) + s * W[k] + vers * W2[k];
    var u = cross(w, v), wv = dot(w, v), T = new Array(16);
    for (var i = 0; i < 3; i++) {
      var t = u[i] - (R[3 * i] * u[0] + R[3 * i + 1] * u[1] + R[3 * i + 2] * u[2]) + w[i] * wv * theta;
      T[4 * i] = R[3 * i]; T[4 * i + 1] = R[3 * i + 1]; T[4 * i + 2] = R[3 * i + 2]; T[4 * i + 3] = t;
    }
    T[12] = 0; T[13] = 0; T[14] = 0; T[15] = 1;
    return T;
  }
  // Ad(T) ξ = (R ω, R v + p × R ω)
  function adjointApply(T, xi) {
    var Rw = [0, 0, 0], Rv = [0, 0, 0];
    for (var i = 0; i < 3; i++) {
      Rw[i] = T[4 * i] * xi[0] + T[4 * i + 1] * xi[1] + T[4 * i + 2] * xi[2];
      Rv[i] = T[4 * i] * xi[3] + T[4 * i + 1] * xi[4] + T[4 * i + 2] * xi[5];
    }
    var pxw = cross([T[3], T[7], T[11]], Rw);
    return [Rw[0], Rw[1], Rw[2], Rv[0] + pxw[0], Rv[1] + pxw[1], Rv[2] + pxw[2]];
  }

  var S = D.S, M = flat(D.M), H = D.link_homes.map(flat);
  var driven = D.driven.map(function (d) { return {parent: d[0], C: flat(d[1]), xi: d[2], k: d[3], a: d[4]}; });
  var nodes = D.nodes.map(function (x) { return {path: x[0], frame: x[1], X: x[2] === null ? null : flat(x[2])}; });

  // Tool pose T (16), frames F (base, chain links, driven links), space Jacobian J (6 × n, row-major).
  function kinematics(q) {
    var P = eye(), J = new Array(6 * n).fill(0), F = [eye()];
    for (var i = 0; i < m; i++) {
      var col = adjointApply(P, S[i]), k = D.index[i], a = D.multiplier[i];
      for (var r = 0; r < 6; r++) J[r * n + k] += a * col[r];
      P = mul(P, expTwist(S[i], a * q[k] + D.offset[i]));
      F.push(mul(P, H[i]));
    }
    driven.forEach(function (d) { F.push(mul(mul(F[d.parent], d.C), expTwist(d.xi, d.a * q[d.k]))); });
    return {T: mul(P, M), F: F, J: J};
  }

  // ------------------------------------------------------------------ manipulability (urdfkin.dexterity)
  // Singular values of A (r × k, k ≤ r, flat row-major) by one-sided Jacobi (Hestenes): rotate pairs of
  // columns until all are orthogonal; the singular values are then the column norms (accurate to about
  // 1e-16 of the largest, so that a singular J gives values below SINGULAR_RTOL, as numpy's SVD does).
  function singularValues(A, r, k) {
    for (var sweep = 0; sweep < 60; sweep++) {
      var rotated = false;
      for (var p = 0; p < k; p++) {
        for (var qq = p + 1; qq < k; qq++) {
          var alpha = 0, beta = 0, gamma = 0;
          for (var i = 0; i < r; i++) {
            var x = A[i * k + p], y = A[i * k + qq];
            alpha += x * x; beta += y * y; gamma += x * y;
          }
          if (gamma === 0 || Math.abs(gamma) <= 1e-15 * Math.sqrt(alpha * beta)) continue;
          rotated = true;
          var zeta = (beta - alpha) / (2 * gamma);
          var t = (zeta >= 0 ? 1 : -1) / (Math.abs(zeta) + Math.sqrt(1 + zeta * zeta));
          var c = 1 / Math.sqrt(1 + t * t), s = c * t;
          for (i = 0; i < r; i++) {
            var u = A[i * k + p], v = A[i * k + qq];
            A[i * k + p] = c * u - s * v; A[i * k + qq] = s * u + c * v;
          }
        }
      }
      if (!rotated) break;
    }
    var out = [];
    for (p = 0; p < k; p++) {
      var norm = 0;
      for (i = 0; i < r; i++) norm += A[i * k + p] * A[i * k + p];
      out.push(Math.sqrt(norm));
    }
    return out.sort(function (x, y) { return y - x; });
  }
  // w (product of the min(6, n) largest singular values) and the condition number of the world-aligned
  // Jacobian (v of the tip origin: v + ω × t), as urdfkin.dexterity.manipulability
  function manipulability(J, T) {
    var t = [T[3], T[7], T[11]], Jw = J.slice();
    for (var c = 0; c < n; c++) {
      var wt = cross([J[c], J[n + c], J[2 * n + c]], t);
      for (var i = 0; i < 3; i++) Jw[(3 + i) * n + c] = J[(3 + i) * n + c] + wt[i];
    }
    if (n === 0) return {w: 0, cond: Infinity};
    var sv;
    if (n <= 6) {
      sv = singularValues(Jw, 6, n);
    } else {  // Jᵀ (n × 6)
      var Jt = new Array(6 * n);
      for (var r = 0; r < 6; r++) for (c = 0; c < n; c++) Jt[c * 6 + r] = Jw[r * n + c];
      sv = singularValues(Jt, n, 6);
    }
    sv = sv.map(function (x) { return x > SINGULAR_RTOL * sv[0] ? x : 0; });
    var k = sv.length, w = sv.reduce(function (x, y) { return x * y; }, 1);
    return {w: w, cond: sv[k - 1] > 0 ? sv[0] / sv[k - 1] : Infinity};
  }

  // ------------------------------------------------------------------ the scene (Meshcat's own commands)
  function colMajor(T) {
    return [T[0], T[4], T[8], T[12], T[1], T[5], T[9], T[13], T[2], T[6], T[10], T[14], T[3], T[7], T[11], T[15]];
  }
  function setTransform(path, T) { viewer.handle_command({type: "set_transform", path: path, matrix: colMajor(T)}); }
  function pose(K) {
    nodes.forEach(function (node) { setTransform(node.path, node.X ? mul(K.F[node.frame], node.X) : K.F[node.frame]); });
    setTransform(D.tool, K.T);
  }

  // Fit the camera, from the three-quarter view D.view, to the bounding box of the scene as drawn (the
  // robot at home, its frames and axes): the box is centred on the orbit target and fills the view.
  function fitCamera() {
    var THREE = MeshCat.THREE, root = viewer.scene_tree.find(D.root.split("/").filter(Boolean));
    viewer.scene.updateMatrixWorld(true);
    // three.js world coordinates are y-up: Meshcat rotates its scene; the box is wanted in Meshcat's (z-up)
    var box = new THREE.Box3().setFromObject(root.object).applyMatrix4(viewer.scene.matrixWorld.clone().invert());
    if (box.isEmpty()) return;
    var c = box.getCenter(new THREE.Vector3()), o = D.root_offset;
    var shift = [o[0] - c.x, o[1] - c.y, o[2] - c.z];
    setTransform(D.root, [1, 0, 0, shift[0], 0, 1, 0, shift[1], 0, 0, 1, shift[2], 0, 0, 0, 1]);
    var d = D.view, len = Math.sqrt(dot(d, d));
    d = [d[0] / len, d[1] / len, d[2] / len];
    var right = cross([-d[0], -d[1], -d[2]], [0, 0, 1]), rl = Math.sqrt(dot(right, right));
    right = [right[0] / rl, right[1] / rl, right[2] / rl];
    var up = cross(right, [-d[0], -d[1], -d[2]]);
    var pane = $("meshcat-pane"), aspect = Math.max(pane.offsetWidth, 1) / Math.max(window.innerHeight, 1);
    var tanV = Math.tan(viewer.camera.fov * Math.PI / 360) / CAMERA_MARGIN, tanH = tanV * aspect, dist = 0;
    var lo = box.min.clone().sub(c), hi = box.max.clone().sub(c);
    for (var corner = 0; corner < 8; corner++) {
      var p = [corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z];
      dist = Math.max(dist, dot(p, d) + Math.abs(dot(p, right)) / tanH, dot(p, d) + Math.abs(dot(p, up)) / tanV);
    }
    dist = Math.max(dist, 1e-3);
    var cam = "/Cameras/default/rotated/<object>";  // the camera's parent is rotated +90° about x: (X, Z, −Y)
    viewer.handle_command({type: "set_property", path: cam, property: "position",
                           value: [dist * d[0], dist * d[2], -dist * d[1]]});
    viewer.handle_command({type: "set_property", path: cam, property: "near", value: dist / 100});
    viewer.handle_command({type: "set_property", path: cam, property: "far", value: dist * 100});
  }

  // ------------------------------------------------------------------ the panel
  var q = D.home.slice(), sliders = [], values = [];
  for (var k = 0; k < n; k++) { sliders.push($("urdfkin-slider-" + k)); values.push($("urdfkin-value-" + k)); }
  var tCells = $("urdfkin-T").getElementsByTagName("td"), jCells = $("urdfkin-J").getElementsByTagName("td");
  var DEG = 180 / Math.PI;
  function shown(k, x) { return D.joints[k].type === "P" ? x.toFixed(4) : (x * DEG).toFixed(2); }
  function fixed(x, digits) { var s = x.toFixed(digits); return /^-0\.0*$/.test(s) ? s.slice(1) : s; }
  var notes = {view: "", link: ""};  // a problem of the 3D view stays; one of the link goes with the link
  function message(text, slot) {
    notes[slot || "link"] = text || "";
    var el = $("urdfkin-message"), all = [notes.view, notes.link].filter(Boolean).join(" ");
    el.textContent = all;
    el.hidden = !all;
  }

  function update(K) {
    var outside = [];
    for (var k = 0; k < n; k++) {
      var j = D.joints[k], x = q[k];
      sliders[k].value = String(Math.min(Math.max(x, j.min), j.max));
      if (document.activeElement !== values[k]) values[k].value = shown(k, x);
      var out = (j.lower !== null && x < j.lower) || (j.upper !== null && x > j.upper);
      $("urdfkin-row-" + k).classList.toggle("uk-out", out);
      if (out) outside.push(j.name);
    }
    var lim = $("urdfkin-limits");
    lim.textContent = outside.length ? "outside the joint limits: " + outside.join(", ") : "within the joint limits";
    lim.classList.toggle("uk-warn", outside.length > 0);
    var T = K.T;
    $("urdfkin-position").textContent = "(" + [T[3], T[7], T[11]].map(function (x) { return fixed(x, 4); }).join(", ") + ")";
    var pitch = Math.atan2(-T[8], Math.sqrt(T[0] * T[0] + T[4] * T[4]));
    var rpy = [Math.atan2(T[9], T[10]), pitch, Math.atan2(T[4], T[0])];
    $("urdfkin-rpy").textContent = "(" + rpy.map(function (x) { return fixed(x * DEG, 2); }).join(", ") + ")";
    for (var c = 0; c < 16; c++) tCells[c].textContent = fixed(T[c], 4);
    for (c = 0; c < 6 * n; c++) jCells[c].textContent = fixed(K.J[c], 4);
    var mw = manipulability(K.J, T), wEl = $("urdfkin-w"), warn = mw.w < D.warn_fraction * D.w_ref;
    wEl.textContent = mw.w.toPrecision(4);
    wEl.classList.toggle("uk-warn", warn);
    $("urdfkin-w-note").textContent = (warn ? "near a singularity; " : "") + "condition number " +
      (isFinite(mw.cond) ? mw.cond.toPrecision(4) : "∞") + (D.w_ref > 0 ? "; " + (mw.w / D.w_ref).toFixed(2) + "× the median" : "");
    $("urdfkin-state").textContent = JSON.stringify({q: q, T: rows(T, 4, 4), J: rows(K.J, 6, n), w: mw.w});
  }

  // Without a viewer (no WebGL) the numbers still work; the scene is left alone.
  var hasViewer = typeof viewer !== "undefined" && typeof MeshCat !== "undefined";
  function apply(newQ) {
    q = newQ.slice();
    var K = kinematics(q);
    if (hasViewer) pose(K);
    update(K);
    return K;
  }

  // ------------------------------------------------------------------ URL state: #q=v1,v2,… (radians/metres)
  var written = null, timer = null;
  function parseHash(hash) {
    var text = hash.replace(/^#/, "");
    if (text === "") return {q: null};
    var match = /^q=(.*)$/.exec(text);
    if (!match) return {error: "the link's fragment #" + text + " is not #q=v1,v2,…"};
    var parts = decodeURIComponent(match[1]).split(",");
    if (parts.length !== n) {
      return {error: "the link's #q= has " + parts.length + " value" + (parts.length === 1 ? "" : "s") + "; " +
                     D.name + " has " + n + " joint variables (" + D.joints.map(function (j) { return j.name; }).join(", ") + ")"};
    }
    var out = [];
    for (var k = 0; k < n; k++) {
      var s = parts[k].trim(), x = Number(s);
      if (s === "" || !isFinite(x)) return {error: "the link's #q= value " + (k + 1) + " (“" + s + "”) is not a finite number"};
      out.push(x);
    }
    return {q: out};
  }
  function fromHash() {
    if (location.hash === written) return;
    var parsed = parseHash(location.hash);
    if (parsed.error) {
      message("Ignored: " + parsed.error + ". Showing home.");
      apply(D.home);
    } else {
      message("");
      apply(parsed.q === null ? D.home : parsed.q);
    }
  }
  function writeHash() {
    timer = null;
    written = "#q=" + q.map(String).join(",");
    try { history.replaceState(null, "", written); } catch (e) { location.replace(written); }
    message("");
  }
  function changed(newQ) {
    apply(newQ);
    if (timer !== null) clearTimeout(timer);
    timer = setTimeout(writeHash, HASH_DELAY_MS);
  }

  // ------------------------------------------------------------------ wiring
  sliders.forEach(function (el, k) {
    el.addEventListener("input", function () { var x = q.slice(); x[k] = Number(el.value); changed(x); });
  });
  values.forEach(function (el, k) {
    el.addEventListener("change", function () {
      var v = Number(el.value);
      if (el.value.trim() === "" || !isFinite(v)) { el.value = shown(k, q[k]); return; }
      var x = q.slice();
      x[k] = D.joints[k].type === "P" ? v : v / DEG;
      changed(x);
      el.value = shown(k, x[k]);
    });
  });
  $("urdfkin-home").addEventListener("click", function () { changed(D.home); });
  $("urdfkin-zero").addEventListener("click", function () { changed(new Array(n).fill(0)); });
  $("urdfkin-random").addEventListener("click", function () {
    changed(D.joints.map(function (j) { return j.min + Math.random() * (j.max - j.min); }));
  });
  window.addEventListener("hashchange", fromHash);

  try {
    apply(D.home);
    if (hasViewer) fitCamera();
    else message("The 3D view could not start (WebGL unavailable?); the numbers below still follow the sliders.", "view");
    fromHash();
  } catch (e) {
    message("urdfkin: the page's script failed: " + e, "view");
    throw e;
  }
})();
