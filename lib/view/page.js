// fullcycle-view: plays the episodes embedded in #view-data (lib/episode_view.h says the layout)
// top-down on a canvas. The URL fragment #episode=E&frame=F (0-based, E in the page's list)
// selects what is shown; #drawn receives, as JSON, the rectangles drawn last (canvas pixels), so
// that a test can read back what the page drew.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('view-data').textContent);
  const episodes = data.episodes;
  const road = data.road;
  const CRASHED = 1, OBSTACLE = 2, OFF_ROAD = 4;  // vehicle flags
  const TERMINATED = 1, TRUNCATED = 2;           // frame flags
  const COLOURS = {
    ego: '#2ca02c', traffic: '#1f77b4', obstacle: '#ff7f0e', crash: '#d62728',
    road: '#5f5f5f', marking: '#ffffff', text: '#222222',
  };
  const MARGIN = 18;      // [px] above and below the road
  const EGO_AT = 0.3;     // the ego's place across the canvas (highway-env's centering_position)
  const STRIPE = 5, STRIPE_ON = 3;  // [m] lane-marking period and dash (highway-env's)
  const TICK = 50;        // [m] distance marks along the road

  const $ = (id) => document.getElementById(id);
  const canvas = $('road');
  const ctx = canvas.getContext('2d');
  const view = { episode: 0, frame: 0, timer: null, scale: Number($('zoom').value) };

  function fixed(value, digits) {
    return value === null || value === undefined ? '\u2013' : Number(value).toFixed(digits);
  }
  function baseName(path) { return String(path).split('/').pop(); }
  function actionName(ep, action) {
    return action === undefined ? '\u2013' : (ep.action_names[action] || String(action));
  }
  function element(tag, attributes, text) {
    const node = document.createElement(tag);
    Object.entries(attributes || {}).forEach(([k, v]) => node.setAttribute(k, v));
    if (text !== undefined) node.textContent = text;
    return node;
  }

  // --- the episode list -------------------------------------------------------------------
  function episodeLabel(ep, i) {
    const parts = [i + ': ' + baseName(ep.file), 'episode ' + ep.episode, ep.steps + ' steps',
                   'return ' + fixed(ep['return'], 2)];
    if (ep.crashed) parts.push('crashed');
    return parts.join(' \u00b7 ');
  }
  function fillEpisodeList() {
    const select = $('episode');
    episodes.forEach((ep, i) => {
      select.appendChild(element('option', { value: i }, episodeLabel(ep, i)));
    });
  }

  // --- drawing ----------------------------------------------------------------------------
  function resizeCanvas(ep) {
    const width = 960;
    const height = Math.round(2 * MARGIN + ep.lanes * road.lane_width * view.scale);
    const ratio = window.devicePixelRatio || 1;
    canvas.style.width = width + 'px';
    canvas.style.height = height + 'px';
    canvas.width = Math.round(width * ratio);
    canvas.height = Math.round(height * ratio);
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    return { width: width, height: height };
  }

  function drawRoad(ep, size, egoX, toX, toY) {
    const s = view.scale, w = road.lane_width;
    ctx.fillStyle = COLOURS.road;
    ctx.fillRect(0, toY(-w / 2), size.width, ep.lanes * w * s);
    ctx.strokeStyle = COLOURS.marking;
    ctx.lineWidth = 2;
    for (let i = 0; i <= ep.lanes; i++) {
      const y = toY(-w / 2 + i * w);
      const edge = i === 0 || i === ep.lanes;
      ctx.setLineDash(edge ? [] : [STRIPE_ON * s, (STRIPE - STRIPE_ON) * s]);
      ctx.lineDashOffset = edge ? 0 : ((egoX - size.width * EGO_AT / s) % STRIPE) * s;
      ctx.beginPath();
      ctx.moveTo(0, y);
      ctx.lineTo(size.width, y);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.fillStyle = COLOURS.text;
    ctx.font = '11px sans-serif';
    const first = Math.ceil((egoX - size.width * EGO_AT / s) / TICK) * TICK;
    for (let x = first; toX(x) < size.width; x += TICK) {
      ctx.fillRect(toX(x), size.height - MARGIN + 2, 1, 5);
      ctx.fillText(x + ' m', toX(x) + 3, size.height - 4);
    }
  }

  // Draws one vehicle [x, y, heading, flags]; returns its centre and size if it is in sight.
  function drawVehicle(v, kind, size, toX, toY) {
    const s = view.scale, length = road.vehicle_length * s, width = road.vehicle_width * s;
    const cx = toX(v[0]), cy = toY(v[1]);
    if (cx < -length || cx > size.width + length) return null;
    ctx.save();
    ctx.translate(cx, cy);
    ctx.rotate(v[2]);
    ctx.fillStyle = COLOURS[kind];
    ctx.fillRect(-length / 2, -width / 2, length, width);
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#000000';
    ctx.strokeRect(-length / 2, -width / 2, length, width);
    if (kind !== 'obstacle') {  // the windscreen shows which way it faces
      ctx.fillStyle = 'rgba(0, 0, 0, 0.45)';
      ctx.fillRect(length / 2 - 0.22 * length, -width / 2 + 1, 0.12 * length, width - 2);
    }
    ctx.restore();
    const crashed = (v[3] & CRASHED) !== 0;
    if (crashed) {
      ctx.strokeStyle = COLOURS.crash;
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.arc(cx, cy, 0.75 * length, 0, 2 * Math.PI);
      ctx.stroke();
    }
    return { x: round2(cx), y: round2(cy), w: round2(length), h: round2(width), kind: kind,
             crashed: crashed, off_road: (v[3] & OFF_ROAD) !== 0 };
  }
  function round2(value) { return Math.round(value * 100) / 100; }

  function draw() {
    const ep = episodes[view.episode], frame = ep.frames[view.frame];
    const size = resizeCanvas(ep);
    const s = view.scale, egoX = frame.e[0];
    const toX = (x) => size.width * EGO_AT + (x - egoX) * s;
    const toY = (y) => MARGIN + (y + road.lane_width / 2) * s;
    ctx.clearRect(0, 0, size.width, size.height);
    drawRoad(ep, size, egoX, toX, toY);
    const drawn = [];
    frame.o.forEach((v, index) => {
      const rect = drawVehicle(v, (v[3] & OBSTACLE) ? 'obstacle' : 'traffic', size, toX, toY);
      if (rect) { rect.index = index; drawn.push(rect); }
    });
    const ego = drawVehicle(frame.e, 'ego', size, toX, toY);
    if (ego.crashed) {  // above the ring, outlined so that it reads over the road
      ctx.font = 'bold 12px sans-serif';
      ctx.textAlign = 'center';
      const y = Math.max(12, ego.y - 0.75 * ego.w - 5);
      ctx.lineWidth = 3;
      ctx.strokeStyle = '#ffffff';
      ctx.strokeText('CRASH', ego.x, y);
      ctx.fillStyle = COLOURS.crash;
      ctx.fillText('CRASH', ego.x, y);
      ctx.textAlign = 'start';
    }
    const box = canvas.getBoundingClientRect();
    $('drawn').textContent = JSON.stringify({
      episode: view.episode, frame: view.frame, t: frame.t, scale: s,
      canvas: { left: round2(box.left + canvas.clientLeft + window.scrollX),
                top: round2(box.top + canvas.clientTop + window.scrollY),
                width: size.width, height: size.height },
      ego: ego, vehicles: drawn,
    });
  }

  // --- the side panel ---------------------------------------------------------------------
  function episodeReturn(ep, upTo) {
    let total = 0;
    for (let i = 1; i <= upTo; i++) total += ep.frames[i].r;
    return total;
  }

  function showReadout(ep, frame) {
    $('time').textContent = 't = ' + frame.t + ' / ' + (ep.frames.length - 1);
    $('speed').textContent = fixed(frame.s, 2) + ' m/s (' + fixed(frame.s * 3.6, 0) + ' km/h)';
    const action = $('action');
    action.textContent = actionName(ep, frame.a);
    if (frame.g !== undefined && frame.a !== frame.g) action.textContent += ' (random: epsilon)';
    let reward = fixed(frame.r, 3);
    if (frame.cr !== undefined && frame.cr !== frame.r) {
      reward += ' (clean ' + fixed(frame.cr, 3) + ')';
    }
    $('reward').textContent = reward;
    $('return').textContent = fixed(episodeReturn(ep, view.frame), 3);
    const status = [];
    if (frame.e[3] & CRASHED) status.push('CRASHED');
    if (frame.e[3] & OFF_ROAD) status.push('off road');
    if (frame.f & TERMINATED) status.push('terminated');
    if (frame.f & TRUNCATED) status.push('truncated');
    $('status').textContent = status.length ? status.join(', ') : 'driving';
    $('status').className = frame.e[3] & CRASHED ? 'bad' : '';
    $('frame-label').textContent = 'frame ' + view.frame + ' / ' + (ep.frames.length - 1);
  }

  function showDecision(ep, frame) {
    const decision = $('decision');
    decision.textContent = '';
    if (frame.q === undefined) {
      decision.appendChild(element('span', { class: 'muted' }, ep.agent
        ? 'The reset: no decision yet.' : 'This file has no agent data (not an agent recording).'));
      return;
    }
    const attacked = frame.g !== frame.c;
    decision.appendChild(element('div', {}, 'acted on: ' + actionName(ep, frame.g)));
    decision.appendChild(element('div', {}, 'clean observation: ' + actionName(ep, frame.c)));
    decision.appendChild(element('div',
      { id: 'attack-effect', class: attacked ? 'attacked' : 'muted' },
      attacked ? 'the perturbation changed the action' : 'same action on the clean observation'));
  }

  function showQValues(ep, frame) {
    const bars = $('qbars');
    bars.textContent = '';
    if (frame.q === undefined) return;
    const low = Math.min(...frame.q), high = Math.max(...frame.q);
    frame.q.forEach((q, a) => {
      const row = element('div', { class: 'qrow' + (a === frame.g ? ' greedy' : '') +
                                            (a === frame.c ? ' clean' : '') });
      row.appendChild(element('span', { class: 'qname' }, actionName(ep, a)));
      const bar = row.appendChild(element('span', { class: 'qbar' }));
      const share = high > low ? 0.1 + 0.9 * (q - low) / (high - low) : 1;
      const width = (100 * share).toFixed(1) + '%';
      bar.appendChild(element('span', { class: 'qfill', style: 'display:block;width:' + width }));
      row.appendChild(element('span', { class: 'qvalue' }, fixed(q, 3)));
      bars.appendChild(row);
    });
  }

  function showPerturbation(ep, frame) {
    const box = $('perturbation');
    box.textContent = '';
    $('perturbation-title').hidden = !ep.agent;
    if (frame.q === undefined) return;
    if (frame.p === undefined) {
      box.appendChild(element('span', { class: 'muted' },
                              'none: the agent saw the clean observation'));
      return;
    }
    const largest = Math.max(...frame.p.flat().map(Math.abs));
    const table = element('table');
    const head = table.appendChild(element('tr'));
    head.appendChild(element('th', {}, 'row'));
    ep.features.forEach((name) => head.appendChild(element('th', {}, name)));
    frame.p.forEach((values, r) => {
      const tr = table.appendChild(element('tr'));
      tr.appendChild(element('th', {}, r === 0 ? 'ego' : String(r)));
      values.forEach((d) => {
        const alpha = largest > 0 ? Math.abs(d) / largest : 0;
        const colour = d > 0 ? '214, 39, 40' : '31, 119, 180';
        const background = 'background: rgba(' + colour + ', ' + (0.6 * alpha).toFixed(2) + ')';
        tr.appendChild(element('td', { style: background }, d === 0 ? '0' : d.toFixed(3)));
      });
    });
    box.appendChild(table);
    box.appendChild(element('div', { class: 'muted' }, 'largest |delta| ' + largest.toFixed(4)));
  }

  // --- navigation -------------------------------------------------------------------------
  // An index into a list of `length`: +Infinity is the last, anything below 0 (or NaN) the first.
  function clampIndex(value, length) {
    if (value === Infinity) return length - 1;
    return value >= 0 ? Math.min(length - 1, Math.floor(value)) : 0;
  }

  function show(episode, frame) {
    view.episode = clampIndex(episode, episodes.length);
    const ep = episodes[view.episode];
    view.frame = clampIndex(frame, ep.frames.length);
    const f = ep.frames[view.frame];
    $('episode').value = String(view.episode);
    $('slider').max = String(ep.frames.length - 1);
    $('slider').value = String(view.frame);
    const info = [ep.generator, ep.config, ep.attacks ? 'attacks: ' + ep.attacks : 'no attacks',
                  ep.lanes + ' lanes', ep.obstacles ? ep.obstacles + ' obstacles' : ''];
    $('episode-info').textContent = info.filter((x) => x).join(' \u00b7 ');
    draw();
    showReadout(ep, f);
    showDecision(ep, f);
    showQValues(ep, f);
    showPerturbation(ep, f);
    const hash = '#episode=' + view.episode + '&frame=' + view.frame;
    if (location.hash !== hash) {
      try { history.replaceState(null, '', hash); } catch (e) { /* file:// in some browsers */ }
    }
  }

  function fromHash() {
    const params = new URLSearchParams(location.hash.replace(/^#/, ''));
    show(Number(params.get('episode') || 0), Number(params.get('frame') || 0));
  }

  function stop() {
    if (view.timer !== null) clearInterval(view.timer);
    view.timer = null;
    $('play').innerHTML = '&#9654;';
  }
  function play() {
    const ep = episodes[view.episode];
    if (view.frame >= ep.frames.length - 1) show(view.episode, 0);
    $('play').innerHTML = '&#9646;&#9646;';
    view.timer = setInterval(() => {
      if (view.frame >= episodes[view.episode].frames.length - 1) { stop(); return; }
      show(view.episode, view.frame + 1);
    }, 1000 / Number($('rate').value));
  }
  function toggle() { if (view.timer === null) play(); else stop(); }
  function step(delta) { stop(); show(view.episode, view.frame + delta); }

  function bind() {
    const click = (id, action) => $(id).addEventListener('click', (event) => {
      action();
      event.currentTarget.blur();  // keys stay with the page, not the button
    });
    click('first', () => step(-Infinity));
    click('prev', () => step(-1));
    click('play', toggle);
    click('next', () => step(1));
    click('last', () => step(Infinity));
    $('slider').addEventListener('input', () => {
      stop();
      show(view.episode, Number($('slider').value));
    });
    $('episode').addEventListener('change', () => { stop(); show(Number($('episode').value), 0); });
    $('zoom').addEventListener('change', () => { view.scale = Number($('zoom').value); draw(); });
    $('rate').addEventListener('change', () => { if (view.timer !== null) { stop(); play(); } });
    window.addEventListener('hashchange', fromHash);
    document.addEventListener('keydown', (event) => {
      const tag = event.target.tagName;
      if (tag === 'SELECT' || tag === 'INPUT') return;
      const keys = {
        ' ': toggle, ArrowRight: () => step(1), ArrowLeft: () => step(-1),
        Home: () => step(-Infinity), End: () => step(Infinity),
        PageDown: () => { stop(); show(view.episode + 1, 0); },
        PageUp: () => { stop(); show(view.episode - 1, 0); },
      };
      if (keys[event.key]) { event.preventDefault(); keys[event.key](); }
    });
  }

  if (episodes.length === 0) {
    document.body.appendChild(element('p', {}, 'No episodes in the files given.'));
    return;
  }
  fillEpisodeList();
  bind();
  fromHash();
  document.body.dataset.ready = '1';
})();
