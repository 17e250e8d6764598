// Scrolling time series (uPlot): force (the composed master force, its
// max over each frame's ticks, each fixture's force), the distance from the
// master tool to the surface and to the path, and the slave's measured force.
import uPlot from 'uplot';
import { FIXTURE_COLOURS } from './scene3d.js';

const WINDOW_S = 20;  // seconds shown

function norm(f) { return f ? Math.hypot(f[0], f[1], f[2]) : null; }

class Series {
  constructor(el, title, yLabel, series) {
    this.el = el;
    this.title = title;
    this.yLabel = yLabel;
    this.setSeries(series);
  }

  setSeries(series) {
    if (this.plot) this.plot.destroy();
    this.series = series;
    this.data = [[], ...series.map(() => [])];
    const { width, height } = this.size();
    this.plot = new uPlot({
      title: this.title, width, height,
      scales: { x: { time: false } },
      legend: { live: true },  // the values under the cursor
      cursor: { drag: { x: false, y: false } },
      axes: [
        { stroke: '#8a93a1', grid: { stroke: '#262b33' }, label: 't (s)', labelSize: 14, size: 30 },
        { stroke: '#8a93a1', grid: { stroke: '#262b33' }, label: this.yLabel, labelSize: 14, size: 44 },
      ],
      series: [{ label: 't' }, ...series.map((s) => ({ label: s.label, stroke: s.stroke, width: s.width || 1.25, dash: s.dash, spanGaps: false }))],
    }, this.data, this.el);
    this.dirty = false;
  }

  size() {
    const w = Math.max(this.el.clientWidth, 200);
    return { width: w, height: 150 };
  }

  push(t, values) {
    const last = this.data[0].length ? this.data[0][this.data[0].length - 1] : -Infinity;
    if (t < last) this.clear();  // a replay seek back, or a new run
    // The same time again (a paused replay, a run's final tick repeated):
    // nothing new, and the window would never cut it.
    else if (t === last) return;
    this.data[0].push(t);
    values.forEach((v, i) => this.data[i + 1].push(v === undefined ? null : v));
    let cut = 0;
    while (cut < this.data[0].length && this.data[0][cut] < t - WINDOW_S) cut += 1;
    if (cut > 0) this.data.forEach((a) => a.splice(0, cut));
    this.dirty = true;
  }

  clear() {
    this.data.forEach((a) => { a.length = 0; });
    this.dirty = true;
  }

  draw() {
    if (!this.dirty) return;
    this.plot.setData(this.data);
    this.dirty = false;
  }

  resize() {
    const { width, height } = this.size();
    if (width !== this.plot.width) this.plot.setSize({ width, height });
  }
}

export class Plots {
  constructor(forceEl, distanceEl, slaveEl) {
    this.force = new Series(forceEl, 'force', 'N', this.forceSeries([]));
    this.distance = new Series(distanceEl, 'distance', 'mm', [
      { label: 'to surface', stroke: '#9fb4c8' }, { label: 'to path', stroke: '#4fc3f7' }]);
    this.slave = new Series(slaveEl, 'slave force', 'N', [{ label: '|slave f|', stroke: '#e04fd0' }]);
    this.fixtureKey = '';
  }

  forceSeries(names) {
    return [
      { label: '|master f|', stroke: '#ff9c2a', width: 1.75 },
      { label: 'max', stroke: '#ff9c2a', dash: [4, 4], width: 1 },
      ...names.map((n, i) => ({ label: n, stroke: FIXTURE_COLOURS[i % FIXTURE_COLOURS.length] })),
    ];
  }

  setFixtures(names) {
    const key = names.join('\u0000');
    if (key === this.fixtureKey) return;
    this.fixtureKey = key;
    this.force.setSeries(this.forceSeries(names));
  }

  clear() { [this.force, this.distance, this.slave].forEach((s) => s.clear()); }

  push(frame, fixtureCount) {
    const t = frame.t;
    const fx = frame.fixtures || [];
    const perFixture = [];
    for (let i = 0; i < fixtureCount; ++i) {
      const f = fx.find((x) => x.index === i);
      perFixture.push(f && f.f ? norm(f.f) : null);
    }
    // a frame that covers no new tick has no maximum of its own
    const st = frame.stats;
    const fmax = st && st.samples > 0 && Number.isFinite(st.f_max) ? st.f_max : null;
    this.force.push(t, [norm(frame.master && frame.master.f), fmax, ...perFixture]);
    const d = frame.distance || {};
    const mm = (x) => (x === null || x === undefined ? null : x * 1000);
    this.distance.push(t, [mm(d.surface), mm(d.path)]);
    this.slave.push(t, [frame.slave ? norm(frame.slave.f) : null]);
  }

  draw() { [this.force, this.distance, this.slave].forEach((s) => s.draw()); }
  resize() { [this.force, this.distance, this.slave].forEach((s) => s.resize()); }
}
