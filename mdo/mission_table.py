"""The [mission] table of study and vehicle files, read into a Mission in one place.

`site` stands in for `latitude` (components.trajectory.launch_sites); `inclination`
(deg) defaults to the site's latitude and `apogee_altitude` (m) to a circular orbit,
whose altitude `orbit_altitude` then is the perigee's.
"""

from components.trajectory.launch_sites import launch_site
from components.trajectory.vehicle import Mission
from mdo.file_values import flag, number, string

MAX_PAYLOAD = 1.0e6  # kg: ten times any payload ever launched (Saturn V: 140 t to LEO)
MISSION_KEYS = ("payload_mass", "orbit_altitude", "latitude", "site", "earth_rotation",
                "inclination", "apogee_altitude")


def mission_from_table(table):
    """The Mission of a [mission] table whose keys the caller has checked."""
    site = None
    if "site" in table:
        if "latitude" in table:
            raise ValueError("mission: give site or latitude, not both (the site fixes "
                             "the latitude)")
        site = launch_site(string("mission.site", table["site"]))
    latitude = site.latitude if site else number("mission.latitude",
                                                  table.get("latitude", 0.0))
    optional = {key: number(f"mission.{key}", table[key])
                for key in ("inclination", "apogee_altitude") if key in table}
    return Mission(number("mission.orbit_altitude", table["orbit_altitude"]), latitude,
                   flag("mission.earth_rotation", table.get("earth_rotation", False)),
                   site=site.name if site else None, **optional)



def payload_mass(table):
    """The payload mass (kg) of a [mission] table: from 0 to MAX_PAYLOAD."""
    return number("mission.payload_mass", table["payload_mass"], 0.0, MAX_PAYLOAD, "kg")
