// A 3-D replay of one telemetry file: the quad's pose over time with its propellers, the target
// (or the course's waypoints), the bounding box and a trail. World ENU, z up, as in neatpilot.
import {
  AmbientLight, BoxGeometry, BufferAttribute, BufferGeometry, CylinderGeometry,
  DirectionalLight, EdgesGeometry, Euler, GridHelper, Group, Line, LineBasicMaterial,
  LineSegments, Mesh, MeshLambertMaterial, PerspectiveCamera, Scene, SphereGeometry, Vector3,
  WebGLRenderer, Color,
} from 'three';

const armLength = 0.25;  // drawn size; the replay shows where the quad went, not its airframe

function quadModel() {
  const quad = new Group();
  const body = new Mesh(new BoxGeometry(0.12, 0.08, 0.04), new MeshLambertMaterial({ color: 0x444444 }));
  quad.add(body);
  const nose = new Mesh(new BoxGeometry(0.05, 0.03, 0.03), new MeshLambertMaterial({ color: 0xd62728 }));
  nose.position.set(0.08, 0, 0);
  quad.add(nose);
  const props = [];
  // Betaflight Quad X order: 1 rear-right, 2 front-right, 3 rear-left, 4 front-left (FLU)
  const corners = [[-1, -1], [1, -1], [-1, 1], [1, 1]];
  const spin = [1, -1, -1, 1];
  corners.forEach(([fx, fy], i) => {
    const x = (fx * armLength) / Math.SQRT2, y = (fy * armLength) / Math.SQRT2;
    const arm = new Mesh(new BoxGeometry(armLength, 0.015, 0.012), new MeshLambertMaterial({ color: 0x222222 }));
    arm.position.set(x / 2, y / 2, 0);
    arm.rotation.z = Math.atan2(y, x);
    quad.add(arm);
    const prop = new Group();
    const disc = new Mesh(
      new CylinderGeometry(0.11, 0.11, 0.004, 24),
      new MeshLambertMaterial({ color: fx > 0 ? 0xff9896 : 0x9ecae1, transparent: true, opacity: 0.45 }));
    disc.rotation.x = Math.PI / 2;
    prop.add(disc);
    const blade = new Mesh(new BoxGeometry(0.21, 0.018, 0.006), new MeshLambertMaterial({ color: 0x111111 }));
    prop.add(blade);
    prop.position.set(x, y, 0.03);
    quad.add(prop);
    props.push({ group: prop, spin: spin[i] });
  });
  return { quad, props };
}

function boxLines(bounds) {
  const size = [bounds.max[0] - bounds.min[0], bounds.max[1] - bounds.min[1], bounds.max[2] - bounds.min[2]];
  const lines = new LineSegments(
    new EdgesGeometry(new BoxGeometry(...size)),
    new LineBasicMaterial({ color: 0x888888, transparent: true, opacity: 0.5 }));
  lines.position.set((bounds.max[0] + bounds.min[0]) / 2, (bounds.max[1] + bounds.min[1]) / 2,
    (bounds.max[2] + bounds.min[2]) / 2);
  return lines;
}

export class Replay {
  constructor(container, controls) {
    this.container = container;
    this.controls = controls;
    this.flight = null;
    this.time = 0;
    this.index = 0;
    this.playing = false;
    this.speed = 1;
    this.follow = true;
    this.dirty = true;  // drawn only when something changed: an idle page costs no CPU
    this.azimuth = -2.2;
    this.elevation = 0.45;
    this.distance = 3;
    this.scene = new Scene();
    this.scene.background = new Color(0xf4f6f8);
    this.camera = new PerspectiveCamera(50, 16 / 9, 0.02, 200);
    this.camera.up.set(0, 0, 1);
    try {
      this.renderer = new WebGLRenderer({ antialias: false });
    } catch (e) {
      this.renderer = null;
      container.textContent = `3-D replay unavailable: this browser gives no WebGL (${e.message})`;
      return;
    }
    this.renderer.setPixelRatio(1);
    container.appendChild(this.renderer.domElement);
    this.scene.add(new AmbientLight(0xffffff, 1.6));
    const sun = new DirectionalLight(0xffffff, 1.4);
    sun.position.set(3, -4, 8);
    this.scene.add(sun);
    const grid = new GridHelper(20, 40, 0x999999, 0xcccccc);
    grid.rotation.x = Math.PI / 2;  // three's grid lies in x-z; ours is the ground, x-y
    this.scene.add(grid);
    const { quad, props } = quadModel();
    this.quad = quad;
    this.props = props;
    this.scene.add(quad);
    this.world = new Group();  // box, target, waypoints: rebuilt per flight
    this.scene.add(this.world);
    this.trail = null;
    this.bindMouse();
    this.resize();
    window.addEventListener('resize', () => this.resize());
    // 30 frames a second at most: the telemetry has 50 or 100 rows a second, and a page left
    // open beside a training run should take little from it
    this.last = performance.now();
    const frame = (now) => {
      if (now - this.last >= 1000 / 30 - 1) {
        this.tick((now - this.last) / 1000);
        this.last = now;
      }
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  }

  resize() {
    if (!this.renderer) return;
    const w = Math.max(320, Math.min(this.container.clientWidth || 800, 1100));
    const h = Math.round(w * 0.5);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  bindMouse() {
    const canvas = this.renderer.domElement;
    let drag = null;
    canvas.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; });
    window.addEventListener('pointerup', () => { drag = null; });
    window.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.azimuth -= (e.clientX - drag[0]) * 0.01;
      this.elevation = Math.max(-0.2, Math.min(1.5, this.elevation + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      this.dirty = true;
    });
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.distance = Math.max(0.5, Math.min(60, this.distance * Math.exp(e.deltaY * 0.001)));
      this.dirty = true;
    }, { passive: false });
  }

  // flight: {name, telemetry (parsed CSV), bounds, waypoints, hoverRadius}
  load(flight) {
    this.flight = flight;
    this.time = 0;
    this.index = 0;
    if (!this.renderer) return;
    this.world.clear();
    const t = flight.telemetry.columns;
    const n = flight.telemetry.rows;
    if (flight.bounds) this.world.add(boxLines(flight.bounds));
    const targetMaterial = new MeshLambertMaterial({ color: 0x2ca02c, transparent: true, opacity: 0.18, depthWrite: false });
    for (const w of flight.waypoints || []) {
      const s = new Mesh(new SphereGeometry(flight.hoverRadius || 0.3, 20, 14), targetMaterial);
      s.position.set(...w);
      this.world.add(s);
    }
    if ((flight.waypoints || []).length > 1) {
      const g = new BufferGeometry().setFromPoints(flight.waypoints.map((w) => new Vector3(...w)));
      this.world.add(new Line(g, new LineBasicMaterial({ color: 0x2ca02c })));
    }
    // the moving target where the file has one (take-off and landing, the course's carrot)
    this.target = null;
    if (t.target_x_m) {
      this.target = new Mesh(new SphereGeometry(0.05, 12, 8), new MeshLambertMaterial({ color: 0x2ca02c }));
      this.world.add(this.target);
    }
    const positions = new Float32Array(n * 3);
    for (let i = 0; i < n; ++i) {
      positions[3 * i] = t.x_m[i];
      positions[3 * i + 1] = t.y_m[i];
      positions[3 * i + 2] = t.z_m[i];
    }
    const trail = new BufferGeometry();
    trail.setAttribute('position', new BufferAttribute(positions, 3));
    trail.setDrawRange(0, 1);
    this.trail = new Line(trail, new LineBasicMaterial({ color: 0x1f77b4 }));
    this.world.add(this.trail);
    this.controls.scrub.max = String(Math.max(0, n - 1));
    this.show(0);
  }

  duration() {
    if (!this.flight || this.flight.telemetry.rows === 0) return 0;
    const time = this.flight.telemetry.columns.time_s;
    return time[time.length - 1];
  }

  // the last row at or before this time
  indexAt(time) {
    const ts = this.flight.telemetry.columns.time_s;
    let lo = 0, hi = ts.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (ts[mid] <= time) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  show(index) {
    if (!this.flight || this.flight.telemetry.rows === 0) return;
    const t = this.flight.telemetry.columns;
    this.index = index;
    this.time = t.time_s[index];
    this.dirty = true;
    if (!this.renderer) return;
    const deg = Math.PI / 180;
    this.quad.position.set(t.x_m[index], t.y_m[index], t.z_m[index]);
    // roll, pitch, yaw body to world: R = Rz(yaw) Ry(pitch) Rx(roll)
    this.quad.setRotationFromEuler(new Euler(t.roll_deg[index] * deg, t.pitch_deg[index] * deg, t.yaw_deg[index] * deg, 'ZYX'));
    if (this.target) this.target.position.set(t.target_x_m[index], t.target_y_m[index], t.target_z_m[index]);
    this.trail.geometry.setDrawRange(0, index + 1);
    this.controls.scrub.value = String(index);
    this.controls.clock.textContent = `${this.time.toFixed(2)} s / ${this.duration().toFixed(1)} s`;
  }

  tick(dt) {
    if (!this.renderer || !this.flight || !(this.playing || this.dirty)) return;
    this.dirty = false;
    const t = this.flight.telemetry.columns;
    if (this.playing) {
      const next = this.time + dt * this.speed;
      if (next >= this.duration()) {
        this.playing = false;
        this.controls.play.textContent = 'play';
      }
      this.show(this.indexAt(Math.min(next, this.duration())));
      this.time = Math.min(next, this.duration());
      // propellers turn with their motor's output (0..1)
      this.props.forEach((p, i) => {
        const m = t[`m${i + 1}`] ? t[`m${i + 1}`][this.index] || 0 : 0;
        p.group.rotation.z += p.spin * m * dt * this.speed * 60;
      });
    }
    const centre = this.follow ? this.quad.position.clone() : new Vector3(0, 0, 1);
    this.camera.position.set(
      centre.x + this.distance * Math.cos(this.elevation) * Math.cos(this.azimuth),
      centre.y + this.distance * Math.cos(this.elevation) * Math.sin(this.azimuth),
      centre.z + this.distance * Math.sin(this.elevation));
    this.camera.lookAt(centre);
    this.renderer.render(this.scene, this.camera);
  }

  setPlaying(on) {
    if (on && this.time >= this.duration()) this.show(0);
    this.playing = on;
    this.controls.play.textContent = on ? 'pause' : 'play';
  }

  // what the page test reads
  state() {
    return {
      flight: this.flight ? this.flight.name : null,
      time: this.time,
      index: this.index,
      playing: this.playing,
      webgl: !!this.renderer,
      position: this.quad ? [this.quad.position.x, this.quad.position.y, this.quad.position.z] : null,
      quaternion: this.quad ? [this.quad.quaternion.w, this.quad.quaternion.x, this.quad.quaternion.y, this.quad.quaternion.z] : null,
    };
  }
}
