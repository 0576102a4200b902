// The kit's 3D viewer (assembly.html): the assembled parts in their colours, orbit / pan / zoom
// (OrbitControls: mouse and touch), an explode slider that opens the cuts in BSP order, a click
// to pick a part, the assembly steps, connectors and seams. Data: window.CHOPPER_KIT (kit.js).
// Runs from file:// with no network. For tests the canvas gets data-viewer-parts and
// data-viewer-steps after its first frame; #explode=T&step=S in the address sets the controls.
(function () {
  'use strict';
  var kit = window.CHOPPER_KIT;
  var canvas = document.getElementById('viewer-canvas');
  // Any error of the page is kept where a test (or a user's bug report) can read it.
  window.addEventListener('error', function (e) {
    document.body.setAttribute('data-viewer-error', String(e.message));
  });
  if (!kit || !canvas || !window.THREE || !THREE.OrbitControls) return;

  function floats(b64) {
    var bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Float32Array(bytes.buffer);
  }
  function indices(b64) {
    var bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Uint32Array(bytes.buffer);
  }

  var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true,
                                          preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f4);
  var camera = new THREE.PerspectiveCamera(35, 1, kit.diagonal / 100, kit.diagonal * 20);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.75));
  var key = new THREE.DirectionalLight(0xffffff, 0.55);
  camera.add(key);
  key.position.set(1, 2, 3);
  scene.add(camera);

  // The model turns inside `model` so that its up direction is the screen's (+y in three.js).
  var model = new THREE.Group();
  scene.add(model);
  var centre = new THREE.Vector3().fromArray(kit.centre);

  var parts = kit.parts.map(function (p, index) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(floats(p.positions), 3));
    g.setIndex(new THREE.BufferAttribute(indices(p.indices), 1));
    g.computeVertexNormals();
    var material = new THREE.MeshPhongMaterial({color: new THREE.Color(p.colour), flatShading: true,
                                               shininess: 20, transparent: true, opacity: 1});
    var mesh = new THREE.Mesh(g, material);
    var holder = new THREE.Group();
    holder.add(mesh);
    var seams = null;
    if (p.seams) {
      var lines = new THREE.BufferGeometry();
      lines.setAttribute('position', new THREE.BufferAttribute(floats(p.seams), 3));
      seams = new THREE.LineSegments(lines, new THREE.LineBasicMaterial({color: 0x111111}));
      holder.add(seams);
    }
    holder.position.sub(centre);
    model.add(holder);
    mesh.userData.part = index;
    return {data: p, mesh: mesh, holder: holder, material: material, seams: seams, connectors: []};
  });
  var connectorMeshes = [];
  kit.connectors.forEach(function (c) {
    var geometry = new THREE.CylinderGeometry(c.radius, c.radius, 2 * c.depth, 12);
    var material = new THREE.MeshBasicMaterial({color: 0x202020, transparent: true, opacity: 0.35,
                                               depthTest: false});
    var m = new THREE.Mesh(geometry, material);
    m.renderOrder = 2;
    m.position.fromArray(c.position);
    m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0),
                                    new THREE.Vector3().fromArray(c.axis).normalize());
    if (parts[c.part]) {
      parts[c.part].holder.add(m);
      parts[c.part].connectors.push(m);
    } else {
      model.add(m);
    }
    connectorMeshes.push(m);
  });

  // Explode as exploded.png (src/kit/explode.h): cut k opens over its own slice of the slider,
  // the root first, by a distance that shrinks with depth.
  var levels = 1;
  kit.cuts.forEach(function (c) { levels = Math.max(levels, c.depth + 1); });
  function offset(p, t, out) {
    out.set(0, 0, 0);
    p.data.sides.forEach(function (s) {
      var c = kit.cuts[s[0]];
      var open = Math.min(1, Math.max(0, t * levels - c.depth));
      var d = open * c.distance * (s[1] ? 1 : -1);
      out.x += c.normal[0] * d; out.y += c.normal[1] * d; out.z += c.normal[2] * d;
    });
    return out;
  }

  var explode = document.getElementById('viewer-explode');
  var showConnectors = document.getElementById('viewer-connectors');
  var stepLabel = document.getElementById('viewer-step-label');
  var stepText = document.getElementById('viewer-step-text');
  var info = document.getElementById('viewer-info');
  var state = {explode: 0, step: 0, picked: -1, slide: 0};
  var tmp = new THREE.Vector3();

  function place() {
    var step = state.step > 0 ? kit.steps[state.step - 1] : null;
    parts.forEach(function (p, i) {
      offset(p, state.explode, tmp);
      var inStep = !step || step.fixed.indexOf(i) >= 0 || step.moving.indexOf(i) >= 0;
      if (step && step.moving.indexOf(i) >= 0) {
        var d = state.slide * step.gap;
        tmp.x += step.normal[0] * d; tmp.y += step.normal[1] * d; tmp.z += step.normal[2] * d;
      }
      p.holder.position.copy(tmp).sub(centre);
      p.material.opacity = inStep ? 1 : 0.12;
      p.material.depthWrite = inStep;
      // A faded part's seams and connectors would only clutter the step.
      if (p.seams) p.seams.visible = inStep;
      p.connectors.forEach(function (m) { m.visible = inStep && showConnectors.checked; });
      p.material.emissive.setHex(i === state.picked ? 0x553300 : 0x000000);
    });
  }

  function showStep() {
    var n = kit.steps.length;
    if (state.step === 0) {
      stepLabel.textContent = 'All ' + parts.length + ' parts (' + n + ' steps)';
      stepText.innerHTML = '';
    } else {
      var s = kit.steps[state.step - 1];
      stepLabel.textContent = 'Step ' + state.step + ' of ' + n + ': ' + s.title;
      stepText.innerHTML = s.text;
    }
    state.slide = state.step > 0 ? 1 : 0;
  }

  function showInfo() {
    if (state.picked < 0) { info.textContent = 'Click a part to see it.'; return; }
    var p = parts[state.picked].data;
    info.innerHTML = '<b>Part ' + p.number + '</b> — <a href="' + p.file + '">' + p.file + '</a><br>' +
      'print box ' + p.print_size.map(function (v) { return v.toFixed(0); }).join(' × ') +
      ' mm, ' + p.grams.toFixed(1) + ' g, ' + p.hours.toFixed(1) + ' h' +
      (p.labels.length ? '<br>labels: ' + p.labels.join(', ') : '');
  }

  // Up: the model's up direction is shown upwards; the button turns through the six axes.
  var ups = [kit.up, [0, 0, 1], [0, 1, 0], [1, 0, 0], [0, 0, -1], [0, -1, 0], [-1, 0, 0]];
  var upIndex = 0;
  function applyUp() {
    var u = new THREE.Vector3().fromArray(ups[upIndex]).normalize();
    model.quaternion.setFromUnitVectors(u, new THREE.Vector3(0, 1, 0));
    document.getElementById('viewer-up').textContent =
        'Up: ' + ups[upIndex].map(function (v) { return Math.round(v * 100) / 100; }).join(', ');
  }

  var controls = new THREE.OrbitControls(camera, canvas);
  controls.enableDamping = false;
  function resetView() {
    camera.position.set(0.9, 0.55, 1.6).normalize().multiplyScalar(kit.diagonal * 2.0);
    controls.target.set(0, 0, 0);
    controls.update();
  }

  function resize() {
    var w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== w || canvas.height !== h) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }
  }

  var frames = 0;
  function frame() {
    resize();
    if (state.step > 0 && state.slide > 0) state.slide = Math.max(0, state.slide - 0.025);
    place();
    controls.update();
    renderer.render(scene, camera);
    if (frames++ === 0) {
      canvas.setAttribute('data-viewer-parts', String(parts.length));
      canvas.setAttribute('data-viewer-steps', String(kit.steps.length));
    }
    requestAnimationFrame(frame);
  }

  explode.addEventListener('input', function () { state.explode = explode.value / 100; });
  document.getElementById('viewer-prev').addEventListener('click', function () {
    state.step = (state.step + kit.steps.length) % (kit.steps.length + 1); showStep();
  });
  document.getElementById('viewer-next').addEventListener('click', function () {
    state.step = (state.step + 1) % (kit.steps.length + 1); showStep();
  });
  document.getElementById('viewer-up').addEventListener('click', function () {
    upIndex = (upIndex + 1) % ups.length; applyUp();
  });
  document.getElementById('viewer-reset').addEventListener('click', resetView);
  showConnectors.addEventListener('change', function () {
    connectorMeshes.forEach(function (m) { m.visible = showConnectors.checked; });
  });

  // A click (not a drag) picks the part under the pointer.
  var down = null, ray = new THREE.Raycaster(), pointer = new THREE.Vector2();
  canvas.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    var r = canvas.getBoundingClientRect();
    pointer.set((e.clientX - r.left) / r.width * 2 - 1, -(e.clientY - r.top) / r.height * 2 + 1);
    ray.setFromCamera(pointer, camera);
    var hits = ray.intersectObjects(parts.filter(function (p) { return p.material.opacity > 0.5; })
                                         .map(function (p) { return p.mesh; }));
    state.picked = hits.length ? hits[0].object.userData.part : -1;
    showInfo();
  });

  var hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var p = kv.split('='); if (p.length === 2) hash[p[0]] = parseFloat(p[1]);
  });
  if (hash.explode >= 0) { explode.value = Math.round(hash.explode * 100); state.explode = hash.explode; }
  if (hash.step >= 0) state.step = Math.min(kit.steps.length, Math.floor(hash.step));
  applyUp();
  resetView();
  showStep();
  if (hash.step >= 0) state.slide = 0;
  showInfo();
  requestAnimationFrame(frame);
})();
