from enum import StrEnum


class PlotPlot(StrEnum):
    ACCELERATION_SVG = "acceleration.svg"
    COMFORT_SVG = "comfort.svg"
    CONTACT_FORCES_SVG = "contact-forces.svg"
    COUPLER_SVG = "coupler.svg"
    FLOOR_PSD_SVG = "floor-psd.svg"
    HEATMAP_SVG = "heatmap.svg"
    KDB_SVG = "kdb.svg"
    KDC_SVG = "kdc.svg"
    POWER_SVG = "power.svg"
    RESIDUALS_SVG = "residuals.svg"
    ROUTE_COMFORT_SVG = "route-comfort.svg"
    ROUTE_SVG = "route.svg"
    SMOOTHNESS_SVG = "smoothness.svg"
    STOPS_SVG = "stops.svg"
    SWEEP_SVG = "sweep.svg"
    TRACE_SVG = "trace.svg"
    TRACK_PSD_SVG = "track-psd.svg"
    TRADE_OFF_SVG = "trade-off.svg"

    def __str__(self) -> str:
        return str(self.value)
