// quadbal replay viewer (inlined into replay.html by src/report/replay.rs).
//
// It places what the run's JSON blob says, frame by frame: no physics, no kinematics, and no
// per-robot logic (every size below is the model's, or a fraction of its standing height, so
// a 2.5 kg Solo12 and an 87 kg HyQ look alike). World z is up, as in the simulation.
//
// window.quadbalReplay is a small API for tests and the curious: seek(t), play(), pause(),
// state() (the frame shown, what is visible), counts (links, feet), scene, renderer, data.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("quadbal-data").textContent);
  const meta = data.meta;
  const fr = data.frames;
  const n = fr.n;
  const H = meta.base_height; // the robot's standing height: the scale of the drawing aids
  const W = meta.weight;

  // ---------------------------------------------------------------- renderer, scene, light
  const view = document.getElementById("view");
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    // Say so on the page rather than leave it blank; the error still reaches the console.
    document.getElementById("label").textContent =
      "This browser gives the page no WebGL, which the 3-D replay needs: " + e.message;
    throw e;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef1f5);
  const camera = new THREE.PerspectiveCamera(40, 1, H * 0.02, H * 200);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  // ---------------------------------------------------------------- ground
  const g0 = meta.ground;
  const extent = Math.max(8 * H, 2);
  const cell = Math.pow(10, Math.floor(Math.log10(H))) ; // 0.1 m cells for a 0.35 m robot
  const grid = new THREE.GridHelper(extent, Math.round(extent / cell), 0x8899aa, 0xc5ccd6);
  grid.rotation.x = Math.PI / 2; // GridHelper lies in x-z; ours is x-y
  grid.position.z = g0 + 1e-4;
  scene.add(grid);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(extent, extent),
    new THREE.MeshLambertMaterial({ color: 0xf8f9fb }));
  floor.position.z = g0 - 1e-4;
  scene.add(floor);

  // ---------------------------------------------------------------- robot
  const size = meta.body.size;
  const body = new THREE.Mesh(new THREE.BoxGeometry(size[0], size[1], size[2]),
    new THREE.MeshStandardMaterial({ color: 0x5b6b7f, metalness: 0.1, roughness: 0.7 }));
  body.name = "body";
  scene.add(body);
  // Unit cylinder along y, stretched between two points each frame.
  const linkRadius = 0.035 * H;
  const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 16);
  const linkMaterial = new THREE.MeshStandardMaterial({ color: 0x9aa7b8, roughness: 0.6 });
  const jointGeometry = new THREE.SphereGeometry(1, 16, 12);
  const jointMaterial = new THREE.MeshStandardMaterial({ color: 0x3d4a5c });
  const footMaterial = new THREE.MeshStandardMaterial({ color: 0x222831, roughness: 0.5 });
  const footSwingMaterial = new THREE.MeshStandardMaterial({ color: 0xe08a1e, roughness: 0.5 });
  const links = [], joints = [], feet = [];
  meta.legs.forEach(function (leg, j) {
    for (let k = 0; k < 3; k++) {
      const link = new THREE.Mesh(unitCylinder, linkMaterial);
      link.name = "link-" + leg.name + "-" + ["hip", "thigh", "shank"][k];
      link.userData.kind = "link";
      scene.add(link); links.push(link);
      const joint = new THREE.Mesh(jointGeometry, jointMaterial);
      joint.scale.setScalar(linkRadius * 1.3);
      joint.name = "joint-" + leg.name + "-" + ["HAA", "HFE", "KFE"][k];
      scene.add(joint); joints.push(joint);
    }
    // The model's foot sphere; a point foot (radius 0) gets a small marker.
    const r = leg.foot_radius > 0 ? leg.foot_radius : 0.6 * linkRadius;
    const foot = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14), footMaterial);
    foot.name = "foot-" + leg.name;
    foot.userData.kind = "foot";
    foot.userData.radius = leg.foot_radius;
    scene.add(foot); feet.push(foot);
  });

  // ---------------------------------------------------------------- arrows
  const yAxis = new THREE.Vector3(0, 1, 0);
  // A solid arrow (shaft and head along +y of a unit-length group), so that it shows at any
  // zoom (a line is one pixel wide). aim(origin, unit direction, length).
  const shaftGeometry = new THREE.CylinderGeometry(1, 1, 1, 12);
  shaftGeometry.translate(0, 0.5, 0);
  const headGeometry = new THREE.ConeGeometry(1, 1, 16);
  headGeometry.translate(0, -0.5, 0);
  function makeArrow(color, thickness) {
    const material = new THREE.MeshStandardMaterial({ color: color, roughness: 0.5 });
    const group = new THREE.Group();
    const shaft = new THREE.Mesh(shaftGeometry, material);
    const head = new THREE.Mesh(headGeometry, material);
    group.add(shaft, head);
    group.aim = function (origin, dir, len) {
      const headLength = Math.min(3.5 * thickness, 0.45 * len);
      group.position.copy(origin);
      group.quaternion.setFromUnitVectors(yAxis, dir);
      shaft.scale.set(thickness, len - headLength, thickness);
      head.scale.set(2.2 * thickness, headLength, 2.2 * thickness);
      head.position.set(0, len, 0);
    };
    return group;
  }

  // ---------------------------------------------------------------- forces, cones, polygon
  // Arrows: a force of one robot weight is 2 H long, so a standing foot's quarter weight is
  // half the standing height.
  const forceScale = 2 * H / W;
  const arrows = [], cones = [], bounds = [];
  const coneHeight = 0.45 * H;
  const coneGeometry = new THREE.ConeGeometry(meta.mu * coneHeight, coneHeight, 32, 1, true);
  // ConeGeometry's apex is at +y; turned, it is at -z, then moved to the origin: opening up.
  coneGeometry.rotateX(-Math.PI / 2);
  coneGeometry.translate(0, 0, coneHeight / 2);
  const coneMaterial = new THREE.MeshBasicMaterial({ color: 0x2ca02c, transparent: true,
    opacity: 0.18, side: THREE.DoubleSide, depthWrite: false });
  // The controller's bound: the inscribed pyramid |Fx|, |Fy| <= mu_A Fz (4 faces, world axes),
  // or the cone of its mu.
  const pyramid = meta.friction_model === "pyramid";
  const boundRadius = (pyramid ? Math.SQRT2 : 1) * meta.mu_controller * coneHeight;
  const boundGeometry = new THREE.ConeGeometry(boundRadius, coneHeight, pyramid ? 4 : 32, 1, true,
    pyramid ? Math.PI / 4 : 0);
  boundGeometry.rotateX(-Math.PI / 2);
  boundGeometry.translate(0, 0, coneHeight / 2);
  const boundEdges = new THREE.EdgesGeometry(boundGeometry);
  const boundMaterial = new THREE.LineBasicMaterial({ color: 0xff7f0e });
  for (let j = 0; j < 4; j++) {
    const a = makeArrow(0x1f77b4, 0.012 * H);
    a.name = "force-" + meta.legs[j].name;
    scene.add(a); arrows.push(a);
    const c = new THREE.Mesh(coneGeometry, coneMaterial);
    c.name = "cone-" + meta.legs[j].name;
    scene.add(c); cones.push(c);
    const b = new THREE.LineSegments(boundEdges, boundMaterial);
    b.name = "bound-" + meta.legs[j].name;
    scene.add(b); bounds.push(b);
  }
  const polyLine = new THREE.LineLoop(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ color: 0x9467bd }));
  polyLine.geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(12), 3));
  polyLine.name = "support-polygon";
  scene.add(polyLine);
  const polyFill = new THREE.Mesh(new THREE.BufferGeometry(),
    new THREE.MeshBasicMaterial({ color: 0x9467bd, transparent: true, opacity: 0.22,
      side: THREE.DoubleSide, depthWrite: false }));
  polyFill.geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(12), 3));
  polyFill.geometry.setIndex([0, 1, 2, 0, 2, 3]);
  scene.add(polyFill);
  const cop = new THREE.Mesh(new THREE.CylinderGeometry(0.03 * H, 0.03 * H, 0.004 * H, 24),
    new THREE.MeshBasicMaterial({ color: 0xd62728 }));
  cop.rotation.x = Math.PI / 2;
  cop.name = "cop";
  scene.add(cop);
  const push = meta.push;
  const pushArrow = makeArrow(0xd62728, 0.022 * H);
  pushArrow.name = "push";
  pushArrow.visible = false;
  // Drawn over everything, so a push is never hidden behind the body.
  pushArrow.traverse(function (o) {
    if (o.material) { o.material.depthTest = false; o.renderOrder = 10; }
  });
  scene.add(pushArrow);
  const pushPoint = push ? new THREE.Vector3().fromArray(push.point) : new THREE.Vector3();
  const pushForce = push ? new THREE.Vector3().fromArray(push.force) : new THREE.Vector3();

  // ---------------------------------------------------------------- one frame
  const va = new THREE.Vector3(), vb = new THREE.Vector3(), vd = new THREE.Vector3();
  function place(link, a, b) {
    vd.subVectors(b, a);
    const len = vd.length();
    link.visible = len > 1e-6;
    if (!link.visible) return;
    link.position.addVectors(a, b).multiplyScalar(0.5);
    link.quaternion.setFromUnitVectors(yAxis, vd.divideScalar(len));
    link.scale.set(linkRadius, len, linkRadius);
  }
  let current = 0;
  function show(i) {
    i = Math.max(0, Math.min(n - 1, i | 0));
    current = i;
    const b = fr.base;
    body.position.set(b[7 * i], b[7 * i + 1], b[7 * i + 2]);
    body.quaternion.set(b[7 * i + 3], b[7 * i + 4], b[7 * i + 5], b[7 * i + 6]);
    const stance = fr.stance[i], down = fr.down[i];
    for (let j = 0; j < 4; j++) {
      const J = fr.joints, o = 36 * i + 9 * j;
      const p = [0, 1, 2].map(function (k) {
        return new THREE.Vector3(J[o + 3 * k], J[o + 3 * k + 1], J[o + 3 * k + 2]);
      });
      const F = fr.feet, f = 12 * i + 3 * j;
      const tip = new THREE.Vector3(F[f], F[f + 1], F[f + 2]);
      for (let k = 0; k < 3; k++) joints[3 * j + k].position.copy(p[k]);
      place(links[3 * j], p[0], p[1]);
      place(links[3 * j + 1], p[1], p[2]);
      place(links[3 * j + 2], p[2], tip);
      feet[j].position.copy(tip);
      const inStance = (stance >> j) & 1;
      feet[j].material = inStance ? footMaterial : footSwingMaterial;
      // Forces and cones at the contact point, the bottom of the foot sphere.
      const contact = new THREE.Vector3(tip.x, tip.y, tip.z - meta.legs[j].foot_radius);
      const Fo = 12 * i + 3 * j, Fv = fr.force;
      va.set(Fv[Fo], Fv[Fo + 1], Fv[Fo + 2]);
      const mag = va.length();
      const pressed = ((down >> j) & 1) && mag > 1e-3 * W;
      arrows[j].visible = !!pressed;
      if (pressed) {
        arrows[j].aim(contact, va.clone().divideScalar(mag), Math.max(mag * forceScale, 0.05 * H));
      }
      cones[j].visible = bounds[j].visible = !!inStance;
      cones[j].position.copy(contact);
      bounds[j].position.copy(contact);
    }
    // Support polygon (the stance feet's hull) and COP, just above the ground.
    const poly = fr.support[i], m = poly.length / 2;
    const lp = polyLine.geometry.attributes.position, fp = polyFill.geometry.attributes.position;
    for (let k = 0; k < 4; k++) {
      const kk = Math.min(k, Math.max(m - 1, 0));
      const x = m ? poly[2 * kk] : 0, y = m ? poly[2 * kk + 1] : 0;
      lp.setXYZ(k, x, y, g0 + 0.002 * H);
      fp.setXYZ(k, x, y, g0 + 0.001 * H);
    }
    lp.needsUpdate = fp.needsUpdate = true;
    polyLine.geometry.setDrawRange(0, m);
    polyLine.visible = m >= 2;
    polyFill.geometry.setDrawRange(0, m >= 4 ? 6 : (m === 3 ? 3 : 0));
    polyFill.visible = m >= 3;
    polyFill.geometry.computeBoundingSphere();
    polyLine.geometry.computeBoundingSphere();
    const cx = fr.cop[2 * i], cy = fr.cop[2 * i + 1];
    cop.visible = cx !== null && cy !== null;
    if (cop.visible) cop.position.set(cx, cy, g0 + 0.003 * H);
    // The push while it acts, pointing along the force with its head where the line of
    // action enters the body box (the push point itself is usually inside the box).
    const t = fr.t[i];
    pushArrow.visible = !!push && t >= push.start - 1e-9 && t < push.end - 1e-9;
    if (pushArrow.visible) {
      const mag = pushForce.length();
      const len = Math.max(mag * forceScale, 0.15 * H);
      const dir = pushForce.clone().divideScalar(mag);
      const at = pushPoint.clone().applyQuaternion(body.quaternion).add(body.position);
      const back = dir.clone().negate().applyQuaternion(body.quaternion.clone().invert());
      const gap = exitDistance(pushPoint, back, size);
      pushArrow.aim(at.addScaledVector(dir, -(gap + len)), dir, len);
    }
    slider.value = String(i);
    timeLabel.textContent = "t = " + t.toFixed(3) + " s / " + meta.duration.toFixed(3) + " s";
    const names = meta.legs.filter(function (_, j) { return (stance >> j) & 1; })
      .map(function (l) { return l.name; });
    label.innerHTML = "<b>" + escapeHtml(meta.scenario + " on " + meta.robot) + "</b> (" +
      escapeHtml(meta.plant + " plant, " + meta.controller) + ")\n" +
      escapeHtml(meta.verdict) + "\nstance: " + (names.join(" ") || "none") +
      (pushArrow.visible ? "   PUSH " + pushForce.length().toFixed(0) + " N" : "") +
      eventsAt(t);
    render();
  }
  // How far from p (body frame, inside or outside the box) along the unit d the ray leaves
  // the box of the model's size centred on the body frame's origin (0 if it never is in it).
  function exitDistance(p, d, sz) {
    let far = Infinity;
    for (let k = 0; k < 3; k++) {
      const pk = p.getComponent(k), dk = d.getComponent(k), h = sz[k] / 2;
      if (Math.abs(dk) < 1e-12) { if (Math.abs(pk) > h) return 0; continue; }
      far = Math.min(far, Math.max((h - pk) / dk, (-h - pk) / dk));
    }
    return Math.max(0, isFinite(far) ? far : 0);
  }
  // The gait's touch-downs and lift-offs on this frame (each is on a frame of its own).
  function eventsAt(t) {
    let text = "";
    [["touchdown", "touch-down"], ["liftoff", "lift-off"]].forEach(function (kind) {
      meta.events[kind[0]].forEach(function (e) {
        if (Math.abs(e[0] - t) < 1e-9) text += "   " + meta.legs[e[1]].name + " " + kind[1];
      });
    });
    return text;
  }
  function escapeHtml(s) {
    return String(s).replace(/[&<>]/g, function (c) {
      return { "&": "&amp;", "<": "&lt;", ">": "&gt;" }[c];
    });
  }
  // The frame at time t: the last one at or before it.
  function frameAt(t) {
    let lo = 0, hi = n - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (fr.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // ---------------------------------------------------------------- orbit camera
  // Drag: orbit about the target; right or shift drag: pan; wheel: zoom.
  const target = new THREE.Vector3(fr.base[0], fr.base[1], g0 + 0.5 * H);
  const orbit = { radius: 5.5 * H, azimuth: -1.05, elevation: 0.38 };
  function placeCamera() {
    const ce = Math.cos(orbit.elevation);
    camera.position.set(
      target.x + orbit.radius * ce * Math.cos(orbit.azimuth),
      target.y + orbit.radius * ce * Math.sin(orbit.azimuth),
      target.z + orbit.radius * Math.sin(orbit.elevation));
    camera.lookAt(target);
  }
  let drag = null;
  renderer.domElement.addEventListener("contextmenu", function (e) { e.preventDefault(); });
  renderer.domElement.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
    renderer.domElement.setPointerCapture(e.pointerId);
  });
  renderer.domElement.addEventListener("pointermove", function (e) {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const s = orbit.radius * 0.0015;
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
      target.addScaledVector(right, -dx * s).addScaledVector(up, dy * s);
    } else {
      orbit.azimuth -= dx * 0.008;
      orbit.elevation = Math.max(-0.1, Math.min(1.5, orbit.elevation + dy * 0.008));
    }
    placeCamera(); render();
  });
  renderer.domElement.addEventListener("pointerup", function () { drag = null; });
  renderer.domElement.addEventListener("wheel", function (e) {
    e.preventDefault();
    orbit.radius = Math.max(0.5 * H, Math.min(60 * H, orbit.radius * Math.exp(e.deltaY * 0.001)));
    placeCamera(); render();
  }, { passive: false });

  // ---------------------------------------------------------------- controls
  const slider = document.getElementById("slider");
  const playButton = document.getElementById("play");
  const speed = document.getElementById("speed");
  const timeLabel = document.getElementById("time");
  const label = document.getElementById("label");
  slider.max = String(n - 1);
  slider.addEventListener("input", function () { pause(); show(Number(slider.value)); });
  let playing = false, clock = 0, last = 0;
  function tick(now) {
    if (!playing) return;
    const dt = Math.min((now - last) / 1000, 0.1);
    last = now;
    clock += dt * Number(speed.value);
    if (clock > fr.t[n - 1]) clock = fr.t[0];
    show(frameAt(clock));
    requestAnimationFrame(tick);
  }
  function play() {
    if (playing) return;
    playing = true;
    playButton.textContent = "Pause";
    clock = current >= n - 1 ? fr.t[0] : fr.t[current];
    last = performance.now();
    requestAnimationFrame(tick);
  }
  function pause() { playing = false; playButton.textContent = "Play"; }
  playButton.addEventListener("click", function () { if (playing) pause(); else play(); });
  document.addEventListener("keydown", function (e) {
    if (e.key === " ") { e.preventDefault(); if (playing) pause(); else play(); }
    else if (e.key === "ArrowRight") { pause(); show(current + 1); }
    else if (e.key === "ArrowLeft") { pause(); show(current - 1); }
  });

  function render() { renderer.render(scene, camera); }
  function resize() {
    const w = view.clientWidth || 800, h = view.clientHeight || 600;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }
  window.addEventListener("resize", resize);
  placeCamera();
  resize();
  show(push ? frameAt(push.start) : 0);

  window.quadbalReplay = {
    data: data, scene: scene, renderer: renderer, camera: camera, THREE: THREE,
    counts: { links: links.length, feet: feet.length, joints: joints.length, frames: n },
    seek: function (t) { pause(); show(frameAt(t)); return fr.t[current]; },
    play: play, pause: pause,
    state: function () {
      return {
        frame: current, t: fr.t[current], playing: playing,
        pushVisible: pushArrow.visible,
        forceArrowsVisible: arrows.filter(function (a) { return a.visible; }).length,
        stanceFeet: cones.filter(function (c) { return c.visible; }).length,
        supportVertices: fr.support[current].length / 2,
        copVisible: cop.visible,
        linksVisible: links.filter(function (l) { return l.visible; }).length,
        feetInScene: scene.children.filter(function (o) { return o.userData.kind === "foot"; }).length,
        linksInScene: scene.children.filter(function (o) { return o.userData.kind === "link"; }).length,
      };
    },
    // Aim the camera (for screenshots): azimuth, elevation (rad), radius in standing heights.
    view: function (azimuth, elevation, radius) {
      orbit.azimuth = azimuth; orbit.elevation = elevation; orbit.radius = radius * H;
      target.set(body.position.x, body.position.y, g0 + 0.5 * H);
      placeCamera(); render();
    },
    ready: true,
  };
})();
