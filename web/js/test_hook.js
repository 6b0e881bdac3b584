// The page's one test hook (web/README.md "Test hook"): what the end-to-end test and the rate
// benchmark must check but a user cannot read off the page (the stored samples behind the curves,
// the markers' times, the stream's counters, the plots' scales for reading their pixels). main.js
// installs it as window.__hstsimTestHook only when the page's address has ?test; everything else
// the tests check is what the page shows. It hands out copies and read-only views, never the
// page's objects, so that a test cannot steer the page through it; its one action, dropLink(),
// is what a network outage does (DevTools' offline emulation leaves an open WebSocket be).

/** A read-only view of a ColumnStore (null when there is none). */
function storeView(s) {
  if (!s) return null;
  return Object.freeze({
    get length() { return s.length; },
    get firstT() { return s.firstT; },
    get lastT() { return s.lastT; },
    columns: () => Object.keys(s.cols),
    at: (c, i) => s.at(c, i),
    lowerBound: (t) => s.lowerBound(t),
    last: (c) => s.last(c),
  });
}

export function testHook({ model, store, board, conn, compare, lineStrip, stats }) {
  const chartOf = (id) => board.charts.find((c) => c.panel.id === id);
  return Object.freeze({
    /** Plain data, copied now: the view, the state, the plots' range and markers, the stream, the runs. */
    snapshot: () => structuredClone({
      view: model.view,
      state: model.state,
      stats,
      plots: { t0: board.t0, t1: board.t1, draws: board.draws, info: board.info('e'), modes: board.modes, faults: board.faults },
      stream: { url: conn.url, protocol: conn.ws?.protocol ?? '', received: conn.received, missed: conn.missed, lastRunning: conn.lastRunning },
      runs: { names: compare.names, colours: Object.fromEntries(compare.colours), epoch: compare.epochs.epoch, others: [...compare.stores.keys()] },
      line: { sections: lineStrip.line?.sections.from.length ?? 0, trainX: lineStrip.trainX },
    }),
    /** The primary run's samples as stored (what the plots draw); `run`: another run of a comparison. */
    store: (run) => storeView(run === undefined ? store : compare.stores.get(run)),
    /**
     * Chart `id` as drawn: its series count, data (copies), x scale, plotting box and the pixel of
     * a value (uPlot's valToPos; `canvas` true: in the canvas's pixels, else CSS px in the box).
     */
    plot: (id) => {
      const c = chartOf(id);
      const { u } = c;
      return {
        id: c.panel.id,
        series: u.series.length,
        ownSeries: c.panel.series.length,
        comparesRuns: !!c.panel.runs,
        runLegendHidden: c.runLegend ? c.runLegend.hidden : true,
        data: u.data.map((d) => Array.from(d ?? [])),
        x: { min: u.scales.x.min, max: u.scales.x.max },
        bbox: { ...u.bbox },
        pos: (v, axis, canvas = true) => u.valToPos(v, axis, canvas),
      };
    },
    /** The ids of the charts, in the page's order. */
    plotIds: () => board.charts.map((c) => c.panel.id),
    /** The line strip's pixel column of position x [m] on its canvas. */
    lineStripPx: (x) => lineStrip.pxOf(x),
    /** Closes the WebSocket as a dropped link would; the page reconnects by itself. */
    dropLink: () => conn.ws?.close(),
  });
}
