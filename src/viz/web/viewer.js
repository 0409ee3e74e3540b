// tactigrasp viewer: draws the scene document embedded in the page (script#tg-scene, written
// by tg::viz) with three.js. Everything it needs is inlined in the page: no server, no network.
//
// Document: title, subtitle, figures [[name, value]], notes [text], camera {position, target,
// up}, legend {title, min, max, unit, stops [[t, colour]]}, chart {title, xlabel, ylabel,
// series [{name, colour, x, y}]}, layers [{name, visible, colour, items}], frames [{label,
// figures, layers {name: items}, transforms {name: 4x4 row-major}}], fps, initial_frame.
// Items: mesh {positions, indices, colour, opacity, flat, pose}, box {size, pose}, cylinder
// {radius, length, pose} (axis z), sphere {radius, pose}, points {positions, size}, lines
// {positions: segment end points}; poses are 4x4 row-major arrays of 16 numbers.
//
// The page reports to the console (and so to a headless browser's log): "tgview: ok {...}"
// once the first frame is drawn, "tgview-error: ..." for any error or warning.
(function () {
  'use strict';
  var errorBox = document.getElementById('tg-error');
  function report(kind, text) {
    if (errorBox) {
      errorBox.style.display = 'block';
      errorBox.textContent += kind + ': ' + text + '\n';
    }
    console.log('tgview-error: ' + kind + ': ' + text);
  }
  window.addEventListener('error', function (e) { report('error', e.message + ' (' + e.lineno + ')'); });
  ['error', 'warn'].forEach(function (level) {
    var original = console[level].bind(console);
    console[level] = function () {
      report(level, Array.prototype.join.call(arguments, ' '));
      original.apply(null, arguments);
    };
  });

  var doc = JSON.parse(document.getElementById('tg-scene').textContent);
  var view = document.getElementById('tg-view');

  // ---- three.js scene -------------------------------------------------------------------
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f5f7, 1);
  view.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(35, 1, 0.001, 100);
  scene.add(camera);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var headlight = new THREE.DirectionalLight(0xffffff, 0.5);
  headlight.position.set(0.3, 0.6, 1);
  camera.add(headlight);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.screenSpacePanning = true;

  function matrixOf(pose) {
    var m = new THREE.Matrix4();
    m.set.apply(m, pose);
    return m;
  }
  function colourOf(item, fallback) { return new THREE.Color(item.colour || fallback || '#888888'); }
  function surfaceMaterial(item, fallback) {
    var opacity = item.opacity === undefined ? 1 : item.opacity;
    return new THREE.MeshLambertMaterial({
      color: colourOf(item, fallback), transparent: opacity < 1, opacity: opacity,
      depthWrite: opacity >= 1, side: THREE.DoubleSide, flatShading: !!item.flat
    });
  }
  function place(object, item) {
    if (item.pose) {
      object.matrixAutoUpdate = false;
      object.matrix.copy(matrixOf(item.pose));
    }
    return object;
  }
  function build(item, fallback) {
    var g;
    switch (item.type) {
      case 'mesh':
        g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(item.positions, 3));
        g.setIndex(item.indices);
        g.computeVertexNormals();
        return place(new THREE.Mesh(g, surfaceMaterial(item, fallback)), item);
      case 'box':
        g = new THREE.BoxBufferGeometry(item.size[0], item.size[1], item.size[2]);
        return place(new THREE.Mesh(g, surfaceMaterial(item, fallback)), item);
      case 'cylinder':
        g = new THREE.CylinderBufferGeometry(item.radius, item.radius, item.length, 24);
        g.rotateX(Math.PI / 2);  // three's cylinders run along y, URDF's along z
        return place(new THREE.Mesh(g, surfaceMaterial(item, fallback)), item);
      case 'sphere':
        g = new THREE.SphereBufferGeometry(item.radius, 20, 14);
        return place(new THREE.Mesh(g, surfaceMaterial(item, fallback)), item);
      case 'points':
        g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(item.positions, 3));
        return place(new THREE.Points(g, new THREE.PointsMaterial({
          color: colourOf(item, fallback), size: item.size || 4, sizeAttenuation: false })), item);
      case 'lines':
        g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(item.positions, 3));
        return place(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: colourOf(item, fallback) })), item);
      default:
        throw new Error('unknown item type ' + item.type);
    }
  }
  function group(items, fallback) {
    var grp = new THREE.Group();
    (items || []).forEach(function (item) { grp.add(build(item, fallback)); });
    return grp;
  }

  // Layers: a group each; frames replace a layer's items or move it. A layer's content at
  // frame k is that of the last frame <= k that names it (or its own items).
  var layers = (doc.layers || []).map(function (spec) {
    var root = new THREE.Group();
    root.matrixAutoUpdate = false;
    var base = group(spec.items, spec.colour);
    root.add(base);
    scene.add(root);
    root.visible = spec.visible !== false;
    return { spec: spec, root: root, base: base, cache: {}, shown: base };
  });
  var frames = doc.frames || [];
  function layerContent(layer, k) {
    for (var i = k; i >= 0; --i) {
      var f = frames[i];
      if (f.layers && f.layers[layer.spec.name] !== undefined) {
        if (!layer.cache[i]) layer.cache[i] = group(f.layers[layer.spec.name], layer.spec.colour);
        return layer.cache[i];
      }
    }
    return layer.base;
  }
  function layerTransform(layer, k) {
    for (var i = k; i >= 0; --i) {
      var t = frames[i].transforms;
      if (t && t[layer.spec.name]) return matrixOf(t[layer.spec.name]);
    }
    return new THREE.Matrix4();
  }

  // ---- side panel -------------------------------------------------------------------------
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) { e.setAttribute(k, attrs[k]); });
    if (text !== undefined) e.textContent = text;
    return e;
  }
  var panel = document.getElementById('tg-panel');
  panel.appendChild(el('h1', {}, doc.title || 'tactigrasp'));
  if (doc.subtitle) panel.appendChild(el('div', { class: 'sub' }, doc.subtitle));
  function figuresTable(rows) {
    var table = el('table');
    (rows || []).forEach(function (r) {
      var tr = el('tr');
      tr.appendChild(el('td', {}, r[0]));
      tr.appendChild(el('td', { class: 'v' }, r[1]));
      table.appendChild(tr);
    });
    return table;
  }
  if (doc.figures && doc.figures.length) {
    panel.appendChild(el('h2', {}, 'Figures'));
    panel.appendChild(figuresTable(doc.figures));
  }
  var stepFigures = null, stepLabel = null, slider = null;
  if (frames.length) {
    panel.appendChild(el('h2', {}, doc.timeline_title || 'Timeline'));
    stepLabel = el('div', { id: 'tg-step' });
    panel.appendChild(stepLabel);
    slider = el('input', { id: 'tg-slider', type: 'range', min: 0, max: frames.length - 1, step: 1 });
    panel.appendChild(slider);
    var bar = el('div');
    var prev = el('button', { id: 'tg-prev' }, '\u25c0'), play = el('button', { id: 'tg-play' }, 'play');
    var next = el('button', { id: 'tg-next' }, '\u25b6');
    bar.appendChild(prev); bar.appendChild(play); bar.appendChild(next);
    panel.appendChild(bar);
    stepFigures = el('div');
    panel.appendChild(stepFigures);
    slider.addEventListener('input', function () { showFrame(+slider.value); });
    prev.addEventListener('click', function () { showFrame(Math.max(0, current - 1)); });
    next.addEventListener('click', function () { showFrame(Math.min(frames.length - 1, current + 1)); });
    var timer = null;
    play.addEventListener('click', function () {
      if (timer) { clearInterval(timer); timer = null; play.textContent = 'play'; return; }
      play.textContent = 'pause';
      timer = setInterval(function () {
        showFrame(current + 1 < frames.length ? current + 1 : 0);
      }, 1000 / (doc.fps || 2));
    });
  }
  panel.appendChild(el('h2', {}, 'Layers'));
  layers.forEach(function (layer) {
    var label = el('label');
    var box = el('input', { type: 'checkbox', 'data-layer': layer.spec.name });
    box.checked = layer.root.visible;
    box.addEventListener('change', function () { layer.root.visible = box.checked; requestRender(); });
    var swatch = el('span', { class: 'swatch' });
    swatch.style.background = layer.spec.colour || '#888';
    label.appendChild(box); label.appendChild(swatch);
    label.appendChild(document.createTextNode(layer.spec.name));
    panel.appendChild(label);
  });
  var reset = el('button', { id: 'tg-reset' }, 'reset view');
  panel.appendChild(reset);
  if (doc.chart) panel.appendChild(chart(doc.chart));
  if (doc.notes && doc.notes.length) {
    panel.appendChild(el('h2', {}, 'Notes'));
    doc.notes.forEach(function (n) { panel.appendChild(el('div', { class: 'note' }, n)); });
  }

  // A line chart on a 2-D canvas (the plan's convergence curve).
  function chart(c) {
    var box = el('div');
    box.appendChild(el('h2', {}, c.title || 'Chart'));
    var cv = el('canvas', { id: 'tg-chart', width: 276, height: 180 });
    box.appendChild(cv);
    var ctx = cv.getContext('2d');
    var xs = [], ys = [];
    c.series.forEach(function (s) { xs = xs.concat(s.x); ys = ys.concat(s.y); });
    var x0 = Math.min.apply(null, xs), x1 = Math.max.apply(null, xs);
    var y0 = Math.min(0, Math.min.apply(null, ys)), y1 = Math.max.apply(null, ys);
    if (x1 <= x0) x1 = x0 + 1;
    if (y1 <= y0) y1 = y0 + 1;
    var L = 44, R = 8, T = 8, B = 30, W = cv.width - L - R, H = cv.height - T - B;
    function px(x) { return L + (x - x0) / (x1 - x0) * W; }
    function py(y) { return T + H - (y - y0) / (y1 - y0) * H; }
    ctx.strokeStyle = '#888'; ctx.strokeRect(L, T, W, H);
    ctx.fillStyle = '#444'; ctx.font = '10px sans-serif';
    ctx.fillText(y1.toPrecision(3), 2, T + 8); ctx.fillText(y0.toPrecision(3), 2, T + H);
    ctx.fillText(String(x0), L, T + H + 12); ctx.fillText(String(x1), L + W - 24, T + H + 12);
    ctx.fillText(c.xlabel || '', L + W / 2 - 30, T + H + 26);
    ctx.save(); ctx.translate(10, T + H / 2 + 20); ctx.rotate(-Math.PI / 2);
    ctx.fillText(c.ylabel || '', 0, 0); ctx.restore();
    c.series.forEach(function (s) {
      ctx.strokeStyle = s.colour || '#06c'; ctx.beginPath();
      for (var i = 0; i < s.x.length; ++i) {
        // a best-so-far curve: steps
        if (i === 0) ctx.moveTo(px(s.x[0]), py(s.y[0]));
        else { ctx.lineTo(px(s.x[i]), py(s.y[i - 1])); ctx.lineTo(px(s.x[i]), py(s.y[i])); }
      }
      ctx.stroke();
    });
    return box;
  }

  // ---- tactile legend ----------------------------------------------------------------------
  if (doc.legend) {
    var lg = doc.legend, legend = el('div', { id: 'tg-legend' });
    legend.appendChild(el('div', { class: 't' }, lg.title));
    var bar = el('canvas', { width: 180, height: 14 });
    var c2 = bar.getContext('2d'), grad = c2.createLinearGradient(0, 0, 180, 0);
    lg.stops.forEach(function (s) { grad.addColorStop(s[0], s[1]); });
    c2.fillStyle = grad; c2.fillRect(0, 0, 180, 14);
    legend.appendChild(bar);
    var range = el('div', { class: 'r' });
    range.appendChild(el('span', {}, lg.min.toFixed(1) + ' ' + lg.unit));
    range.appendChild(el('span', {}, lg.max.toFixed(1) + ' ' + lg.unit));
    legend.appendChild(range);
    view.appendChild(legend);
  }
  view.appendChild(el('div', { id: 'tg-help' }, 'drag: orbit \u00b7 wheel: zoom \u00b7 right-drag: pan'));

  // ---- camera, frames, drawing --------------------------------------------------------------
  function resetView() {
    var c = doc.camera;
    camera.up.fromArray(c.up);
    camera.position.fromArray(c.position);
    controls.target.fromArray(c.target);
    camera.lookAt(controls.target);
    controls.update();
  }
  reset.addEventListener('click', function () { resetView(); requestRender(); });

  var current = 0;
  function showFrame(k) {
    current = k;
    layers.forEach(function (layer) {
      var content = layerContent(layer, k);
      if (content !== layer.shown) {
        layer.root.remove(layer.shown);
        layer.root.add(content);
        layer.shown = content;
      }
      layer.root.matrix.copy(layerTransform(layer, k));
      layer.root.matrixWorldNeedsUpdate = true;
    });
    var f = frames[k];
    slider.value = k;
    stepLabel.textContent = (k + 1) + ' / ' + frames.length + ': ' + f.label;
    stepFigures.textContent = '';
    stepFigures.appendChild(figuresTable(f.figures));
    requestRender();
  }

  function resize() {
    var w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
  var pending = false;
  function render() { pending = false; renderer.render(scene, camera); }
  function requestRender() {
    if (!pending) { pending = true; requestAnimationFrame(render); }
  }
  controls.addEventListener('change', requestRender);
  window.addEventListener('resize', function () { resize(); requestRender(); });

  resize();
  resetView();
  // Served by `tactigrasp view --serve` (127.0.0.1 only): poll the build count, reload on a
  // new build, keeping the camera and the step. Pages opened from disk never do this.
  var served = window.location.protocol === 'http:' && window.location.hostname === '127.0.0.1';
  var kept = served ? JSON.parse(window.sessionStorage.getItem('tg-view') || 'null') : null;
  if (kept) {
    camera.position.fromArray(kept.position);
    controls.target.fromArray(kept.target);
    controls.update();
  }
  if (frames.length) showFrame(kept && kept.frame < frames.length ? kept.frame : doc.initial_frame || 0);
  if (served) {
    var seen = null;
    setInterval(function () {
      var x = new XMLHttpRequest();
      x.open('GET', '/version');
      x.onload = function () {
        if (seen === null) seen = x.responseText;
        if (x.responseText === seen) return;
        window.sessionStorage.setItem('tg-view', JSON.stringify({
          position: camera.position.toArray(), target: controls.target.toArray(), frame: current }));
        window.location.reload();
      };
      x.send();
    }, 1000);
  }
  render();  // drawn before load ends, so a headless screenshot has it
  var triangles = 0;
  scene.traverse(function (o) {
    if (o.isMesh && o.geometry.index) triangles += o.geometry.index.count / 3;
  });
  console.log('tgview: ok ' + JSON.stringify({
    layers: layers.length, frames: frames.length, legend: !!document.getElementById('tg-legend'),
    triangles: triangles
  }));

  // PAGE.html#bench: 120 frames orbiting the camera, each finished (a pixel read back), and
  // the rate logged as "tgview: bench {...}".
  if (window.location.hash === '#bench') {
    var gl = renderer.getContext(), pixel = new Uint8Array(4), n = 120;
    var t0 = performance.now();
    for (var i = 0; i < n; ++i) {
      camera.position.sub(controls.target).applyAxisAngle(camera.up, 2 * Math.PI / n).add(controls.target);
      camera.lookAt(controls.target);
      renderer.render(scene, camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    }
    var seconds = (performance.now() - t0) / 1000;
    console.log('tgview: bench ' + JSON.stringify({ frames: n, seconds: seconds, fps: n / seconds,
                                                     width: view.clientWidth, height: view.clientHeight }));
  }
})();
