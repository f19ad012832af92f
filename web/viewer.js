// The viewer: a glTF motion (one mesh whose morph weights are animated, as
// core/export/motion_gltf.h writes it, or any animated glTF) on a ground grid, with orbit
// controls and a timeline. window.smdViewer lets tests drive it: await smdViewer.ready,
// then smdViewer.setTime(seconds) renders that instant.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const view = document.getElementById('view');
const message = document.getElementById('message');
const playButton = document.getElementById('play');
const slider = document.getElementById('time');
const clock = document.getElementById('clock');
const speed = document.getElementById('speed');

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20242b);
scene.add(new THREE.HemisphereLight(0xeef2ff, 0x404040, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(3, 6, 4);
scene.add(sun);
const grid = new THREE.GridHelper(20, 40, 0x8890a0, 0x454b57);  // 0.5 m squares on y = 0
scene.add(grid);
const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
camera.position.set(2.5, 1.6, 4.0);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0.9, 0);

let mixer = null, action = null, duration = 0, model = null, playing = true;
let readyResolve;
const ready = new Promise((resolve) => { readyResolve = resolve; });

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

// The box the whole motion occupies: the base mesh moved by every morph target.
function motionBox(root) {
  const box = new THREE.Box3();
  root.updateMatrixWorld(true);
  root.traverse((o) => {
    if (!o.isMesh) return;
    const base = o.geometry.attributes.position;
    const targets = o.geometry.morphAttributes.position || [];
    const p = new THREE.Vector3();
    const step = Math.max(1, Math.floor(base.count / 2000));  // a sample of vertices suffices
    for (let i = 0; i < base.count; i += step) {
      p.fromBufferAttribute(base, i).applyMatrix4(o.matrixWorld);
      box.expandByPoint(p);
      for (const t of targets) {
        p.set(base.getX(i) + t.getX(i), base.getY(i) + t.getY(i), base.getZ(i) + t.getZ(i)).applyMatrix4(o.matrixWorld);
        box.expandByPoint(p);
      }
    }
  });
  return box;
}

function frame(box) {
  const center = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3());
  const radius = Math.max(size.x, size.y, size.z, 1.0) * 0.5;
  controls.target.copy(center);
  const distance = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.1;
  camera.position.copy(center).add(new THREE.Vector3(0.55, 0.35, 0.75).normalize().multiplyScalar(distance));
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  grid.position.set(Math.round(center.x), 0, Math.round(center.z));
}

function showTime() {
  const t = action ? action.time : 0;
  slider.value = String(duration > 0 ? t / duration : 0);
  clock.textContent = `${t.toFixed(2)} / ${duration.toFixed(2)} s`;
}

function load(url, name) {
  message.textContent = `loading ${name}…`;
  new GLTFLoader().load(url, (gltf) => {
    if (model) scene.remove(model);
    model = gltf.scene;
    // smd's exports carry no material: a skin tone reads better than three's default grey.
    if (!gltf.parser.json.materials) {
      const skin = new THREE.MeshStandardMaterial({ color: 0xd0a47c, roughness: 0.75 });
      model.traverse((o) => { if (o.isMesh) o.material = skin; });
    }
    scene.add(model);
    frame(motionBox(model));
    mixer = new THREE.AnimationMixer(model);
    const clip = gltf.animations[0];
    duration = clip ? clip.duration : 0;
    if (clip) {
      action = mixer.clipAction(clip);
      action.play();
    }
    const extras = gltf.asset.extras || {};
    message.textContent = `${name}: ${extras.frames ?? '?'} frames at ${extras.fps ?? '?'} fps`;
    playButton.disabled = slider.disabled = !clip;
    readyResolve({ duration, frames: extras.frames, fps: extras.fps });
  }, undefined, (error) => {
    message.textContent = `could not load ${name}: ${error.message || error}`;
    readyResolve({ error: String(error.message || error) });
  });
}

playButton.addEventListener('click', () => {
  playing = !playing;
  playButton.textContent = playing ? 'Pause' : 'Play';
});
slider.addEventListener('input', () => {
  if (!action) return;
  playing = false;
  playButton.textContent = 'Play';
  action.time = Number(slider.value) * duration;
  mixer.update(0);
  showTime();
});
document.getElementById('file').addEventListener('change', (e) => {
  const file = e.target.files[0];
  if (file) load(URL.createObjectURL(file), file.name);
});

const timer = new THREE.Clock();
renderer.setAnimationLoop(() => {
  const dt = timer.getDelta();
  if (mixer && playing) {
    mixer.update(dt * Number(speed.value));
    showTime();
  }
  controls.update();
  renderer.render(scene, camera);
});

const url = new URLSearchParams(location.search).get('url');
if (url) load(url, url.split('/').pop());

window.smdViewer = {
  ready,
  // Pauses at `seconds` and renders that instant.
  setTime(seconds) {
    playing = false;
    playButton.textContent = 'Play';
    if (action) {
      action.time = Math.min(Math.max(seconds, 0), duration);
      mixer.update(0);
    }
    showTime();
    controls.update();
    renderer.render(scene, camera);
  },
};
