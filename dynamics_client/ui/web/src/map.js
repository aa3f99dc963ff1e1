// The map (seed 000 Fig. 3-d) in the run's local NED frame, no tiles: map x = east_m,
// map y = north_m (metres). Layers, bottom to top: the bathymetry image
// (/api/bathymetry.png over [east_min, north_min, east_max, north_max]), operating areas
// (allowed: green outline, forbidden: red fill), side-scan coverage (translucent quads
// between consecutive swath edges), the planned path, the fleet (the run's other vehicles:
// blue tracks and named white markers), the track and the vehicle marker rotated by yaw
// (clockwise from north, as OpenLayers rotates).
import OlMap from 'ol/Map.js';
import View from 'ol/View.js';
import Feature from 'ol/Feature.js';
import ImageLayer from 'ol/layer/Image.js';
import VectorLayer from 'ol/layer/Vector.js';
import ImageStatic from 'ol/source/ImageStatic.js';
import VectorSource from 'ol/source/Vector.js';
import Projection from 'ol/proj/Projection.js';
import LineString from 'ol/geom/LineString.js';
import Point from 'ol/geom/Point.js';
import Polygon from 'ol/geom/Polygon.js';
import { Circle as CircleStyle, Fill, RegularShape, Stroke, Style, Text } from 'ol/style.js';
import { defaults as defaultControls } from 'ol/control/defaults.js';
import ScaleLine from 'ol/control/ScaleLine.js';
import { formatNumber } from './units.js';
import { withToken } from './token.js';

// Coverage quads are not joined across a gap longer than this (sonar off, a new line).
const COVERAGE_GAP_S = 5;

function xy(vertex) {
  return [vertex.east_m || 0, vertex.north_m || 0];
}

function closedRing(vertices) {
  const ring = (vertices || []).map(xy);
  if (ring.length) {
    ring.push(ring[0]);
  }
  return ring;
}

export class ConsoleMap {
  constructor(root, legend) {
    this.root = root;
    this.legend = legend;
    this.extentKey = '';
    this.lastCoverage = null;
    this.trackCount = 0;
    this.follow = false;

    this.areas = new VectorSource();
    this.coverage = new VectorSource();
    this.planned = new VectorSource();
    this.trackLine = new LineString([]);
    this.liveLine = new LineString([]);
    this.vehiclePoint = new Point([0, 0]);
    this.vehicleStyle = new Style({
      image: new RegularShape({
        points: 3, radius: 9, rotateWithView: true,
        fill: new Fill({ color: '#ffc107' }),
        stroke: new Stroke({ color: '#000', width: 1.5 }),
      }),
    });
    const vehicle = new Feature(this.vehiclePoint);
    vehicle.setStyle(this.vehicleStyle);
    const trackSource = new VectorSource({
      features: [new Feature(this.trackLine), new Feature(this.liveLine)],
    });
    this.imageLayer = new ImageLayer();
    // name -> { line, point, style }: the run's other vehicles.
    this.fleet = new Map();
    this.fleetSource = new VectorSource();

    this.projection = new Projection({ code: 'bathyray-ned', units: 'm', extent: [-1000, -1000, 1000, 1000] });
    this.map = new OlMap({
      target: root,
      controls: defaultControls({ attribution: false }).extend([new ScaleLine({ units: 'metric' })]),
      layers: [
        this.imageLayer,
        new VectorLayer({
          source: this.areas,
          style: (feature) => (feature.get('forbidden')
            ? new Style({ fill: new Fill({ color: 'rgba(220,53,69,0.35)' }), stroke: new Stroke({ color: '#dc3545', width: 2 }) })
            : new Style({ stroke: new Stroke({ color: '#198754', width: 2.5 }) })),
        }),
        new VectorLayer({
          source: this.coverage,
          style: new Style({ fill: new Fill({ color: 'rgba(13,202,240,0.25)' }) }),
        }),
        new VectorLayer({
          source: this.planned,
          style: (feature) => (feature.getGeometry().getType() === 'Point'
            ? new Style({ image: new CircleStyle({ radius: 4, fill: new Fill({ color: '#fff' }), stroke: new Stroke({ color: '#6f42c1', width: 2 }) }) })
            : new Style({ stroke: new Stroke({ color: '#6f42c1', width: 2, lineDash: [6, 4] }) })),
        }),
        new VectorLayer({ source: this.fleetSource }),
        new VectorLayer({
          source: trackSource,
          style: new Style({ stroke: new Stroke({ color: '#fd7e14', width: 2.5 }) }),
        }),
        new VectorLayer({ source: new VectorSource({ features: [vehicle] }) }),
      ],
      view: new View({ projection: this.projection, center: [0, 0], zoom: 2 }),
    });
    new ResizeObserver(() => requestAnimationFrame(() => this.map.updateSize())).observe(root);
  }

  setDescription(description) {
    const m = description.map || {};
    const extent = [m.east_min_m || 0, m.north_min_m || 0, m.east_max_m || 0, m.north_max_m || 0];
    const key = extent.join(',');
    const hasExtent = extent[2] > extent[0] && extent[3] > extent[1];
    if (key !== this.extentKey && hasExtent) {
      this.extentKey = key;
      this.projection = new Projection({ code: 'bathyray-ned', units: 'm', extent });
      this.imageLayer.setSource(new ImageStatic({
        url: withToken(`/api/bathymetry.png?v=${encodeURIComponent(key)}`),
        projection: this.projection,
        imageExtent: extent,
        interpolate: true,
      }));
      this.map.setView(new View({ projection: this.projection, extent: this.padded(extent), constrainOnlyCenter: true }));
      this.map.getView().fit(extent, { padding: [10, 10, 10, 10] });
    }
    this.areas.clear();
    for (const area of m.areas || []) {
      const feature = new Feature(new Polygon([closedRing(area.vertices)]));
      feature.set('forbidden', Boolean(area.forbidden));
      feature.set('name', area.name || '');
      this.areas.addFeature(feature);
    }
    this.planned.clear();
    const path = (m.planned_path || []).map(xy);
    if (path.length) {
      this.planned.addFeature(new Feature(new LineString(path)));
      for (const p of path) {
        this.planned.addFeature(new Feature(new Point(p)));
      }
    }
    this.setLegend(m);
  }

  padded(extent) {
    const dx = (extent[2] - extent[0]) * 0.5;
    const dy = (extent[3] - extent[1]) * 0.5;
    return [extent[0] - dx, extent[1] - dy, extent[2] + dx, extent[3] + dy];
  }

  setLegend(m) {
    const min = this.legend.querySelector('[data-role=min]');
    const max = this.legend.querySelector('[data-role=max]');
    min.textContent = `${formatNumber(m.depth_min_m || 0)} m`;
    max.textContent = `${formatNumber(m.depth_max_m || 0)} m`;
  }

  fleetVehicle(name) {
    let vehicle = this.fleet.get(name);
    if (!vehicle) {
      const line = new LineString([]);
      const point = new Point([0, 0]);
      const style = new Style({
        image: new RegularShape({
          points: 3, radius: 7, rotateWithView: true,
          fill: new Fill({ color: '#fff' }), stroke: new Stroke({ color: '#0d6efd', width: 1.5 }),
        }),
        text: new Text({ text: name, offsetY: -14, font: '11px sans-serif',
          fill: new Fill({ color: '#fff' }), stroke: new Stroke({ color: '#000', width: 2 }) }),
      });
      const lineFeature = new Feature(line);
      lineFeature.setStyle(new Style({ stroke: new Stroke({ color: '#6ea8fe', width: 2 }) }));
      const marker = new Feature(point);
      marker.setStyle(style);
      this.fleetSource.addFeatures([lineFeature, marker]);
      vehicle = { line, point, style, placed: false };
      this.fleet.set(name, vehicle);
    }
    return vehicle;
  }

  // The other vehicles' true states (ConsoleState.fleet).
  setFleet(fleet) {
    for (const other of fleet || []) {
      const vehicle = this.fleetVehicle(other.name || '');
      const s = other.state || {};
      vehicle.point.setCoordinates([s.y_m || 0, s.x_m || 0]);
      vehicle.style.getImage().setRotation(s.yaw_rad || 0);
      vehicle.point.changed();
    }
  }

  clearDynamic() {
    this.coverage.clear();
    for (const vehicle of this.fleet.values()) {
      vehicle.line.setCoordinates([]);
    }
    this.trackLine.setCoordinates([]);
    this.liveLine.setCoordinates([]);
    this.lastCoverage = null;
    this.trackCount = 0;
  }

  setHistory(history) {
    this.clearDynamic();
    const own = [];
    for (const point of history.track || []) {
      if (point.vehicle) {
        this.fleetVehicle(point.vehicle).line.appendCoordinate(xy(point));
      } else {
        own.push(xy(point));
      }
    }
    this.trackLine.setCoordinates(own);
    this.trackCount = own.length;
    for (const segment of history.coverage || []) {
      this.addCoverage(segment);
    }
  }

  addTrack(point) {
    if (point.vehicle) {
      this.fleetVehicle(point.vehicle).line.appendCoordinate(xy(point));
      return;
    }
    this.trackLine.appendCoordinate(xy(point));
    this.trackCount += 1;
    this.liveLine.setCoordinates([]);
  }

  addCoverage(segment) {
    const previous = this.lastCoverage;
    this.lastCoverage = segment;
    if (!previous || !segment.port || !segment.starboard || !previous.port || !previous.starboard) {
      return;
    }
    if ((segment.t_s || 0) - (previous.t_s || 0) > COVERAGE_GAP_S) {
      return;
    }
    this.coverage.addFeature(new Feature(new Polygon([[
      xy(previous.port), xy(previous.starboard), xy(segment.starboard), xy(segment.port), xy(previous.port),
    ]])));
  }

  setVehicle(trueState) {
    const p = [trueState.y_m || 0, trueState.x_m || 0];
    this.vehiclePoint.setCoordinates(p);
    this.vehicleStyle.getImage().setRotation(trueState.yaw_rad || 0);
    this.vehiclePoint.changed();
    const coords = this.trackLine.getCoordinates();
    if (coords.length) {
      this.liveLine.setCoordinates([coords[coords.length - 1], p]);
    }
    if (this.follow) {
      this.map.getView().setCenter(p);
    }
  }

  trackPoints() {
    return this.trackCount;
  }
}
