"""Vocabulary of the offline interpreter: number words, units, compass points, verb classes and
object nouns. All tables are immutable (tuples, frozensets, MappingProxyType)."""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import Final

# --- numbers -----------------------------------------------------------------------------------------
SMALL_NUMBERS: Final = MappingProxyType({
    "zero": 0, "oh": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
    "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14,
    "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19,
})
TENS: Final = MappingProxyType({
    "twenty": 20, "thirty": 30, "forty": 40, "fourty": 40, "fifty": 50, "sixty": 60, "seventy": 70,
    "eighty": 80, "ninety": 90,
})
SCALES: Final = MappingProxyType({"hundred": 100, "thousand": 1000, "million": 1_000_000})
SPECIAL_NUMBERS: Final = MappingProxyType({"dozen": 12, "half": 0.5, "quarter": 0.25})
REPEAT_WORDS: Final = MappingProxyType({"once": 1, "twice": 2, "thrice": 3})
ORDINALS: Final = MappingProxyType({
    "first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "last": -1,
})

# --- units (value in SI: metres, degrees, metres per second) ------------------------------------
LENGTH_UNITS: Final = MappingProxyType({
    "m": 1.0, "meter": 1.0, "meters": 1.0, "metre": 1.0, "metres": 1.0, "mtr": 1.0, "mtrs": 1.0,
    "cm": 0.01, "centimeter": 0.01, "centimeters": 0.01, "centimetre": 0.01, "centimetres": 0.01,
    "km": 1000.0, "kilometer": 1000.0, "kilometers": 1000.0, "kilometre": 1000.0, "kilometres": 1000.0,
    "ft": 0.3048, "foot": 0.3048, "feet": 0.3048,
    "yd": 0.9144, "yds": 0.9144, "yrd": 0.9144, "yrds": 0.9144, "yard": 0.9144, "yards": 0.9144, "fts": 0.3048,
    "fathom": 1.8288, "fathoms": 1.8288,
    "nmi": 1852.0, "mile": 1609.344, "miles": 1609.344,
    # a cable (a tenth of a nautical mile); the singular stays an object noun ('inspect the cable')
    "cables": 185.2,
})
ANGLE_UNITS: Final = MappingProxyType({
    "deg": 1.0, "degs": 1.0, "degree": 1.0, "degrees": 1.0,
    "rad": 180.0 / math.pi, "rads": 180.0 / math.pi, "radian": 180.0 / math.pi, "radians": 180.0 / math.pi,
})
# speeds after normalisation ("m/s" -> "mps", "km/h" -> "kmh")
SPEED_UNITS: Final = MappingProxyType({
    "mps": 1.0, "kn": 0.514444, "kt": 0.514444, "kts": 0.514444, "knot": 0.514444, "knots": 0.514444,
    "kmh": 1.0 / 3.6, "kph": 1.0 / 3.6, "mph": 0.44704, "cmps": 0.01,
})
# durations: no task takes a duration, so "for 2 minutes" must be asked about, never dropped
TIME_UNITS: Final = MappingProxyType({
    "s": 1.0, "sec": 1.0, "secs": 1.0, "second": 1.0, "seconds": 1.0, "min": 60.0, "mins": 60.0,
    "minute": 60.0, "minutes": 60.0, "h": 3600.0, "hr": 3600.0, "hrs": 3600.0, "hour": 3600.0, "hours": 3600.0,
})

# units of quantities no task takes (pressure, mass, power, temperature, a share, a rate ...): a number said with
# one is asked about, never dropped ("go to the wreck at 4 bar" had flown to the wreck; "dive to 3 bar", to 3 m)
FOREIGN_UNITS: Final = MappingProxyType({
    **dict.fromkeys(("bar", "bars", "mbar", "millibar", "millibars", "psi", "kpa", "hpa", "mpa", "pa", "pascal",
                     "pascals", "atm", "atms", "atmosphere", "atmospheres"), "a pressure"),
    **dict.fromkeys(("kg", "kgs", "kilos", "kilogram", "kilograms", "gram", "grams", "lb", "lbs", "pound",
                     "pounds", "tonne", "tonnes", "newton", "newtons"), "a mass or a force"),
    **dict.fromkeys(("volt", "volts", "amp", "amps", "ampere", "amperes", "milliamps", "mah", "watt", "watts", "kw",
                     "kilowatt", "kilowatts", "kwh", "wh"), "an electrical quantity"),
    **dict.fromkeys(("celsius", "centigrade", "fahrenheit", "kelvin"), "a temperature"),
    **dict.fromkeys(("percent", "pct"), "a percentage"),
    **dict.fromkeys(("rpm", "hz", "khz", "mhz", "fps"), "a rate"),
    **dict.fromkeys(("litre", "litres", "liter", "liters", "ml", "gallon", "gallons"), "a volume"),
    **dict.fromkeys(("decibel", "decibels", "db", "lux", "ppm", "psu", "megapixel", "megapixels", "mb", "gb"),
                    "a quantity no task takes"),
})

# --- compass (degrees clockwise from north) --------------------------------------------------------
COMPASS: Final = MappingProxyType({
    "north": 0.0, "n": 0.0, "northeast": 45.0, "ne": 45.0, "east": 90.0, "e": 90.0,
    "southeast": 135.0, "se": 135.0, "south": 180.0, "s": 180.0, "southwest": 225.0, "sw": 225.0,
    "west": 270.0, "w": 270.0, "northwest": 315.0, "nw": 315.0,
    "nne": 22.5, "ene": 67.5, "ese": 112.5, "sse": 157.5, "ssw": 202.5, "wsw": 247.5, "wnw": 292.5,
    "nnw": 337.5, "northward": 0.0, "northwards": 0.0, "southward": 180.0, "southwards": 180.0,
    "eastward": 90.0, "eastwards": 90.0, "westward": 270.0, "westwards": 270.0,
})
# single letters are compass points only right after a heading verb or "due"
AMBIGUOUS_COMPASS: Final = frozenset({"n", "e", "s", "w"})
# adjectives selecting among landmarks: axis (0 north, 1 east, 2 down) and sign (+1 max, -1 min)
SPATIAL_ADJECTIVES: Final = MappingProxyType({
    "northern": (0, 1), "northernmost": (0, 1), "northerly": (0, 1), "north": (0, 1),
    "southern": (0, -1), "southernmost": (0, -1), "southerly": (0, -1), "south": (0, -1),
    "eastern": (1, 1), "easternmost": (1, 1), "east": (1, 1),
    "western": (1, -1), "westernmost": (1, -1), "west": (1, -1),
    "deep": (2, 1), "deeper": (2, 1), "deepest": (2, 1),
    "shallow": (2, -1), "shallower": (2, -1), "shallowest": (2, -1),
})
DISTANCE_ADJECTIVES: Final = MappingProxyType({
    "nearest": -1, "closest": -1, "nearer": -1, "closer": -1, "near": -1, "nearby": -1,
    "farthest": 1, "furthest": 1, "farther": 1, "further": 1, "far": 1, "distant": 1,
})

LEFT_WORDS: Final = frozenset({"left", "port", "portside", "anticlockwise", "counterclockwise"})
RIGHT_WORDS: Final = frozenset({"right", "starboard", "clockwise"})

# --- verb classes ----------------------------------------------------------------------------------
VERBS: Final = MappingProxyType({
    # turning
    "turn": "turn", "rotate": "turn", "yaw": "turn", "veer": "turn", "bear": "turn", "steer": "go",
    "swing": "turn", "pivot": "turn", "spin": "turn", "bank": "turn", "wheel": "turn",
    # travelling
    "move": "go", "go": "go", "head": "go", "swim": "go", "travel": "go", "proceed": "go",
    "advance": "go", "drive": "go", "cruise": "go", "continue": "go", "navigate": "go", "sail": "go",
    "transit": "go", "glide": "go", "motor": "go", "progress": "go", "journey": "go", "pilot": "go", "enter": "go",
    "traverse": "go", "cross": "go", "pass": "go", "run": "go", "thread": "go", "get": "go",
    "make": "go", "keep": "go", "push": "go", "explore": "go", "venture": "go", "steam": "go",
    "come": "go", "walk": "go", "fly": "fly", "teleport": "fly", "jump": "fly", "climb": "rise",
    "reach": "reach", "approach": "reach", "visit": "reach", "find": "reach", "locate": "reach",
    "join": "reach", "rendezvous": "reach", "meet": "reach",
    # depth
    "dive": "dive", "descend": "dive", "sink": "dive", "submerge": "dive", "plunge": "dive",
    "settle": "dive",
    "rise": "rise", "ascend": "rise", "surface": "surface", "emerge": "surface", "resurface": "surface",
    "depth": "depth",
    # sensing
    "look": "look", "perceive": "look", "sense": "look", "scan": "look", "observe": "look",
    "perception": "look", "ping": "look", "listen": "look", "watch": "look", "peek": "look",
    "check": "check", "verify": "check", "ensure": "check", "confirm": "check", "test": "check",
    "photograph": "photo", "photo": "photo", "snap": "photo", "shoot": "photo", "capture": "photo",
    "picture": "photo", "image": "photo", "film": "photo", "record": "photo",
    "inspect": "inspect", "examine": "inspect", "investigate": "inspect", "study": "inspect",
    "assess": "inspect", "analyse": "inspect", "analyze": "inspect",
    # the noun as the order ("conduct an inspection of the rock", "then the pipeline for an inspection")
    "inspection": "inspect", "examination": "inspect",
    "survey": "survey", "map": "survey", "chart": "survey", "cover": "survey", "sweep": "survey",
    "mow": "survey", "circle": "survey", "orbit": "survey", "encircle": "survey", "lawnmower": "survey",
    "loop": "survey", "lap": "survey", "laps": "survey", "loops": "survey",
    # "make 3 circles around it", "do two orbits of the buoy": the plural noun names the orbit as 'laps' does
    "circles": "survey", "orbits": "survey", "circuits": "survey",
    "return": "return", "rtb": "return", "retreat": "return", "recover": "return", "home": "return",
    "avoid": "avoid", "stay": "stay", "remain": "stay", "maintain": "stay", "hold": "stay",
    "repeat": "repeat", "do": "do", "perform": "do", "conduct": "do", "undertake": "do", "pull": "do", "execute": "do", "take": "take", "have": "do",
    "hang": "turn", "please": "filler", "now": "filler", "alter": "turn",
    "face": "turn", "follow": "go", "stop": "stop", "halt": "stop", "park": "stop",
    # waiting at a place ends a task there: "transit the channel and wait at the far end" (a wait for a
    # duration is asked about: no task takes one)
    "wait": "stop", "loiter": "stop", "hover": "stop", "linger": "stop", "idle": "stop", "standby": "stop",
    # colloquial: "pop over to the buoy", "bring her home", "drop down 12 m", "u-turn"
    "pop": "go", "hop": "go", "nip": "go", "bring": "go", "drop": "dive", "uturn": "turn",
    # "grab a photo": a photo (grabbing an object is refused before verbs are read: no manipulator)
    "grab": "take",
})
# four-letter orders a three-letter word may be with one letter lost ('tun left 45' is 'turn left 45'), for the
# base speller: only these, since most three-letter words are real words or abbreviations ('rov', 'gps')
SHORT_ORDER_WORDS: Final = frozenset({"turn", "dive", "move", "head", "rise", "sink", "swim", "look", "snap", "down",
                                      "left"})
# nouns that name the canyon region
CANYON_NOUNS: Final = frozenset({
    "canyon", "gorge", "trench", "ravine", "valley", "gully", "gulley", "chasm", "defile", "passage",
    "channel", "gulch", "strait", "straits", "couloir", "crevasse", "fissure", "rift", "corridor", "narrows", "cleft",
    "trough", "chute", "crevice", "furrow", "waterway", "seaway", "canyons", "channels", "gap", "gaps",
})
ENTRY_WORDS: Final = frozenset({"entry", "entrance", "mouth", "start", "beginning", "opening", "inlet"})
EXIT_WORDS: Final = frozenset({"exit", "end", "outlet", "far", "other", "finish", "outflow"})
HOME_WORDS: Final = frozenset({
    "home", "start", "base", "origin", "launch", "dock", "ship", "beginning", "deployment", "mothership",
    "vessel", "boat", "recovery", "initial", "departure",
})
SURFACE_NOUNS: Final = frozenset({"surface", "top"})
# nouns for underwater objects -> canonical word matched against landmark kind / id / description
OBJECT_NOUNS: Final = MappingProxyType({
    "reef": "reef", "reefs": "reef", "coral": "reef", "corals": "reef",
    # a trawler, a dinghy: a boat (the scene's landmark described as one, e.g. a fishing boat wreck)
    "trawler": "boat", "trawlers": "boat", "dinghy": "boat", "skiff": "boat",
    "wreck": "wreck", "wrecks": "wreck", "shipwreck": "wreck", "wreckage": "wreck", "hulk": "wreck",
    "rock": "rock", "rocks": "rock", "boulder": "rock", "outcrop": "rock", "pinnacle": "rock",
    "stone": "rock",
    "pipeline": "pipeline", "pipe": "pipeline", "pipes": "pipeline", "cable": "cable",
    "buoy": "buoy", "marker": "buoy", "float": "buoy",
    "mooring": "mooring", "anchor": "anchor",
    "beacon": "beacon", "transponder": "beacon", "pinger": "beacon",
    "vent": "vent", "vents": "vent", "seep": "vent", "smoker": "vent",
    "kelp": "kelp", "seagrass": "seagrass", "seamount": "seamount", "mound": "mound",
    "sensor": "sensor", "station": "station", "instrument": "sensor", "lander": "lander",
    "cave": "cave", "arch": "arch", "sponge": "sponge", "sponges": "sponge", "garden": "garden",
    # things an operator may name that a scene may or may not have: named, so that a scene without one asks
    "glider": "glider", "gliders": "glider", "container": "container", "containers": "container",
    "barrel": "barrel", "barrels": "barrel", "drum": "barrel", "crate": "crate", "crates": "crate",
    "tyre": "tyre", "tire": "tyre", "tyres": "tyre", "net": "net", "nets": "net", "trap": "trap", "traps": "trap",
    "cannon": "cannon", "cannons": "cannon", "statue": "statue", "aircraft": "aircraft", "plane": "aircraft",
    "airplane": "aircraft", "car": "car", "chain": "chain", "rope": "rope", "pier": "pier", "jetty": "pier",
    "piling": "pier", "pylon": "pier", "platform": "platform", "rig": "platform", "wellhead": "wellhead",
    "turbine": "turbine", "hydrophone": "sensor", "crater": "crater", "sinkhole": "crater", "ledge": "ledge",
    "turtle": "turtle", "shark": "shark", "dolphin": "dolphin", "seal": "seal", "octopus": "octopus",
    "jellyfish": "jellyfish", "lighthouse": "lighthouse",
    "object": "*", "objects": "*", "target": "*", "landmark": "*", "thing": "*", "feature": "*",
    "structure": "*", "site": "*", "poi": "*",
})
AREA_NOUNS: Final = frozenset({
    "area", "region", "zone", "seafloor", "seabed", "bottom", "floor", "patch", "square", "rectangle",
    "box", "field", "sector", "grid", "vicinity", "surroundings", "neighbourhood", "neighborhood", "lawn",
})
PRONOUNS: Final = frozenset({"it", "there", "that", "this", "them", "those", "here", "yonder"})
# destinations no underwater vehicle can reach
IMPOSSIBLE_PLACES: Final = frozenset({
    "moon", "mars", "space", "sky", "sun", "jupiter", "venus", "stars", "star", "clouds",
    "cloud", "heaven", "mountain", "mountains", "everest", "airport", "city", "desert", "volcano",
    "paris", "london", "tokyo", "york", "kitchen", "shop", "store", "supermarket", "mall", "office",
    "galaxy", "universe", "planet", "atmosphere", "air", "land", "highway", "road",
})
# far-off places by name (continents, countries, oceans, islands, coastal cities): water, perhaps, but far
# outside any operating area, so refused for range ("sail to hawaii", "head to Iceland")
FAR_PLACES: Final = frozenset({
    "hawaii", "australia", "america", "africa", "europe", "asia", "antarctica", "china", "japan", "india",
    "england", "france", "spain", "italy", "germany", "canada", "mexico", "brazil", "iceland", "norway",
    "madagascar", "tahiti", "fiji", "bermuda", "california", "florida", "sydney", "berlin", "rome", "moscow",
    "bahamas", "caribbean", "maldives", "azores", "canaries", "galapagos", "philippines", "indonesia", "portugal",
    "greece", "ireland", "scotland", "wales", "chile", "peru", "argentina", "zealand", "singapore", "alaska",
    "greenland", "cuba", "jamaica", "egypt", "atlantic", "pacific", "mediterranean", "arctic", "antarctic",
    "baltic", "seattle", "vancouver", "boston", "miami", "lisbon", "oslo", "dubai", "mumbai", "shanghai",
    "honolulu", "panama", "suez", "gibraltar", "tasmania", "bali", "okinawa", "sicily", "crete", "cyprus",
    "malta", "corsica", "sardinia", "newfoundland", "labrador", "siberia", "korea", "taiwan", "vietnam",
    "thailand", "malaysia", "denmark", "sweden", "finland", "netherlands", "holland", "belgium", "russia",
    "turkey", "croatia", "morocco", "kenya", "somalia", "seychelles", "mauritius", "antilles", "polynesia",
    "micronesia", "melanesia", "samoa", "tonga", "guam", "barbados", "aruba", "oregon", "texas", "maine",
})
# far-off places named in two words ("sail to New York", "head for Cape Town"); also any "New <name>"
FAR_PLACE_PAIRS: Final = frozenset({
    ("new", "york"), ("new", "jersey"), ("new", "orleans"), ("new", "caledonia"), ("new", "guinea"),
    ("new", "zealand"), ("los", "angeles"), ("san", "francisco"), ("san", "diego"), ("hong", "kong"),
    ("cape", "town"), ("sri", "lanka"), ("south", "africa"), ("buenos", "aires"), ("rio", "de"),
    ("puerto", "rico"), ("costa", "rica"), ("el", "salvador"), ("south", "america"), ("north", "america"),
    ("red", "sea"), ("black", "sea"), ("north", "sea"), ("dead", "sea"), ("south", "pole"), ("north", "pole"),
    ("great", "barrier"), ("cape", "horn"),
})
# kinds of geographic place: after a name the scene does not know ("Rottnest Island", "the Bay of Biscay")
# a far-off place; on their own ("the island") a place the scene does not have
GEO_NOUNS: Final = frozenset({
    "harbour", "harbor", "island", "islands", "isle", "isles", "bay", "coast", "coastline", "gulf", "ocean",
    "peninsula", "cape", "atoll", "archipelago", "mainland", "continent", "country", "city", "town", "marina",
    "lagoon", "estuary", "fjord", "lake", "river", "beach", "shore",
})
# places that name no place ("go somewhere interesting"): a question, not a bare step
INDEFINITE_PLACES: Final = frozenset({"somewhere", "anywhere", "someplace", "anyplace", "elsewhere", "everywhere"})
# well-known places deeper than any small AUV can go (depth in metres)
DEEP_PLACES: Final = MappingProxyType({
    "mariana": 10_935.0, "challenger": 10_935.0, "titanic": 3_800.0, "abyss": 4_000.0,
    "abyssal": 4_000.0, "hadal": 6_000.0, "puerto": 8_400.0, "tonga": 10_800.0, "kermadec": 10_000.0,
})
IMPOSSIBLE_VERBS: Final = frozenset({"fly", "teleport", "jump"})
# verbs that ask the vehicle to hit something: refused for safety wherever they appear
UNSAFE_VERBS: Final = frozenset({
    "ram", "rams", "ramming", "crash", "smash", "collide", "bump", "hit", "strike", "torpedo", "attack",
    "destroy", "damage", "sabotage", "scrape", "bash", "slam",
    # blows said the way people say them: "smack into the rock", "whack the buoy"
    "smack", "whack", "thump", "bang", "clobber", "thwack", "wallop",
    # contact verbs: any touch of an object or the seabed is a collision for the vehicle
    "plough", "plow", "nudge", "knock", "poke", "prod", "shove", "barge", "headbutt",
    # driving the vehicle into the seabed or wedging it somewhere: "bury yourself in the sand", "beach her"
    "bury", "burrow", "dig", "wedge", "beach", "graze", "touch", "impale", "sideswipe", "scuttle", "rub",
})
# verbs that ask the vehicle to handle an object: it has no manipulator and no tow point (impossible)
MANIPULATION_VERBS: Final = frozenset({
    "pick", "grab", "grasp", "collect", "retrieve", "fetch", "tow", "drag", "lift", "carry", "haul", "salvage",
    "hoist", "tug", "seize", "scoop",
})
# words that only pad a command ("umm", "thanks a lot", "could you maybe ... for me")
FILLER_WORDS: Final = frozenset({
    "um", "umm", "ummm", "uh", "uhh", "uhm", "er", "erm", "hmm", "hmmm", "mm", "ah", "oh", "alright", "cheers",
    "thanks", "thx", "ty", "basically", "maybe", "perhaps", "kindly", "please", "pls", "plz", "actually",
    "literally", "possibly", "yeah", "yep", "sure", "buddy", "mate", "friend", "cool", "awesome", "lovely",
    "brilliant", "sweet",
    # radio procedure words: acknowledgements, not orders
    "copy", "roger", "wilco", "affirmative", "understood", "righto",
    # words of address: who is spoken to, not what to do ("alright team, ...", "ok guys")
    "team", "guys", "folks", "everyone", "everybody", "skipper", "boss", "sir", "lads", "gents", "chaps", "gang",
    "crew", "y'all", "yall", "mates", "pal", "madam", "captain", "cap'n", "capn", "chief", "dude",
})
# thanks: with the words that only strengthen them ("thanks heaps", "cheers for that")
GRATITUDE_WORDS: Final = frozenset({"thanks", "thank", "thx", "ty", "cheers", "ta", "appreciated", "appreciate",
                                    "obliged", "grateful"})
# words that strengthen thanks from in front ("many thanks", "much appreciated", "big thanks")
GRATITUDE_INTENSIFIERS: Final = frozenset({"many", "much", "big", "huge", "massive", "special", "very", "greatly",
                                           "super"})
FILLER_PHRASES: Final = (
    ("thank", "you"), ("thanks", "a", "lot"), ("thanks", "so", "much"), ("for", "me"), ("for", "us"),
    ("if", "you", "don't", "mind"), ("if", "you", "dont", "mind"), ("if", "that's", "ok"), ("if", "that's", "okay"),
    ("if", "that's", "alright"), ("if", "that's", "fine"), ("if", "you", "can"), ("if", "possible"),
    ("i", "guess"), ("i", "think"), ("you", "know"), ("when", "you're", "ready"),
    ("would", "you", "mind"), ("do", "me", "a", "favour"), ("do", "me", "a", "favor"), ("a", "lot"),
    ("for", "me", "please"), ("i", "mean"), ("kind", "of"), ("sort", "of"),
    # the tokenizer has expanded the contractions by now ("you're" -> "you are")
    ("whenever", "you", "are", "ready"), ("when", "you", "are", "ready"), ("in", "your", "own", "time"),
    ("when", "you", "get", "a", "chance"), ("at", "your", "convenience"), ("if", "you", "would"),
    ("if", "you", "could"), ("real", "quick"), ("right", "away"), ("copy", "that"), ("roger", "that"),
    ("if", "it's", "not", "too", "much", "trouble"), ("no", "rush"),
    # a radio order's closing request: "inspect the pipeline and report (back)": the telemetry reports
    ("we", "are", "done"), ("we", "are", "finished"), ("i", "am", "done"), ("that", "will", "do"),
    ("and", "report", "back"), ("and", "report"), ("then", "report", "back"), ("then", "report"),
    ("report", "back"),
    # a next step said by its joining verb ("go to the wreck, follow up with a survey of it", "finish off with a
    # photo"): the step is the noun after it, as after 'then'
    *((verb, *obj, *part, join) for verb, parts in (("follow", (("up",), ("on",), ())), ("finish", (("off",), ("up",), ())),
                                                   ("round", (("off",),)), ("wrap", (("up",),)),
                                                   ("end", ((),)), ("top", (("off",),)))
      for obj in ((), ("that",), ("it",), ("this",)) for part in parts for join in ("with", "by")
      if (verb, join) != ("end", "by") and (obj or part or verb in {"follow", "finish", "end"})),
    # a greeting with its 'there' or 'again' ("hello there!", "hiya again, ..."): 'there' is not a place here
    *((greeting, word) for greeting in ("hey", "hi", "hello", "hiya", "howdy", "heya", "hullo", "hallo", "yo", "morning",
                                        "afternoon", "evening") for word in ("there", "again")),
    ("when", "convenient"), ("when", "it", "is", "convenient"), ("at", "your", "earliest", "convenience"),
    ("as", "and", "when", "convenient"),
    # Indian English: "kindly do the needful and ..." (the request is what follows)
    ("do", "the", "needful", "and"), ("do", "the", "needful"),
    # a question tag asking for agreement: "..., sound good?", "..., does that work?"
    ("sound", "good"), ("sounds", "good"), ("does", "that", "sound", "good"), ("does", "that", "work"),
    ("is", "that", "ok"), ("is", "that", "okay"), ("is", "that", "alright"), ("that", "ok"), ("all", "good"),
    # requests wrapped in politeness: "would you be so kind as to ...", "any chance you could ..."
    ("would", "you", "be", "so", "kind", "as", "to"), ("be", "so", "kind", "as", "to"), ("be", "a", "dear", "and"),
    ("if", "you", "would", "be", "so", "kind"), ("would", "you", "be", "able", "to"), ("are", "you", "able", "to"),
    ("any", "chance", "you", "could"), ("any", "chance", "of"), ("do", "you", "think", "you", "could"),
    ("is", "it", "possible", "to"), ("would", "it", "be", "possible", "to"), ("i", "was", "wondering", "if"),
    ("if", "you", "please"), ("when", "you", "can"), ("when", "you", "get", "the", "chance"),
    # thinking aloud and greetings: "let's see ...", "good morning!"
    ("let's", "see"), ("lets", "see"), ("let", "me", "see"), ("let", "us", "see"), ("let", "me", "think"),
    ("good", "morning"), ("good", "afternoon"), ("good", "evening"), ("good", "day"), ("morning", "all"),
    ("i", "suppose"), ("i", "reckon"), ("i", "believe"), ("if", "you", "like"),
    ("excuse", "me"), ("sorry", "to", "bother", "you"), ("sorry", "to", "bother"), ("sorry", "to", "trouble", "you"),
    ("sorry", "to", "interrupt"), ("my", "bad"),
    # a closing remark: "..., and that's all", "that is everything for now"
    ("and", "that's", "all"), ("that's", "all"), ("and", "that", "is", "all"), ("that", "is", "all"),
    ("that's", "everything"), ("that", "is", "everything"), ("for", "now"),
    # a mission announced before it is said: "the plan is to ...", "your task is to ..."
    ("the", "plan", "is", "to"), ("the", "plan", "is"), ("here", "is", "the", "plan"), ("here", "the", "plan"),
    ("your", "mission", "is", "to"), ("the", "mission", "is", "to"), ("your", "task", "is", "to"),
    ("the", "task", "is", "to"), ("the", "idea", "is", "to"), ("what", "i", "want", "is", "for", "you", "to"),
    ("what", "i", "need", "is", "for", "you", "to"), ("the", "job", "is", "to"), ("your", "job", "is", "to"),
    ("what", "i", "would", "like", "is"), ("what", "we", "would", "like", "is"), ("what", "i", "want", "is"),
    ("what", "we", "want", "is"), ("what", "we", "need", "is"), ("what", "i", "need", "is"),
    # asides: "(keep clear of the rock while you're at it)", "(stay at 20 m for this one)"
    ("while", "you", "are", "at", "it"), ("for", "this", "one"), ("first", "of", "all"),
    # how soon, said as padding: "go to the wreck with no delay", "survey it without fuss"
    ("with", "no", "delay"), ("with", "no", "fuss"), ("without", "delay"), ("without", "fuss"),
    ("without", "further", "delay"), ("no", "fuss"),
    # a verdict on the request, before or after it: "that would be great", "it'd be lovely if you could ..."
    *((*subject, "be", *very, praise) for subject in (("that", "would"), ("that",), ("thatd",), ("it", "would"),
                                                       ("itd",), ("which", "would"), ("would",))
      for very in ((), ("really",), ("very",), ("super",), ("so",), ("most",), ("just",))
      for praise in ("great", "lovely", "perfect", "brilliant", "grand", "ideal", "amazing", "awesome", "helpful",
                     "wonderful", "fantastic", "excellent", "appreciated", "super", "good", "nice", "fab",
                     "fabulous", "handy", "marvellous", "splendid", "ace", "champion", "cool")),
)
# leading words of a clause that only pad it ("so", "well", "okay")
LEADING_FILLERS: Final = frozenset({"so", "well", "okay", "ok", "alright", "right", "hey", "hi", "hello", "now",
                                    "just", "then", "uh", "um", "oh", "yes", "like", "great", "nice", "perfect",
                                    "excellent", "good", "fine", "wonderful", "super", "hiya", "howdy", "yo",
                                    "greetings", "morning", "afternoon", "evening", "gday", "g'day", "aye",
                                    # apologies that only open a request ("sorry, can you ...", "oops, ...")
                                    "sorry", "apologies", "pardon", "oops", "whoops"})
# references to an unspoken earlier mission: a question, not a refusal
VAGUE_WORDS: Final = frozenset({"usual", "yesterday", "earlier", "previously", "normally", "usually"})
CAMERA_NOUNS: Final = frozenset({
    "photo", "photos", "photograph", "photographs", "picture", "pictures", "pic", "pics", "image",
    "images", "snapshot", "snapshots", "shot", "shots", "snap", "frame", "still", "stills", "selfie",
})
LOOK_NOUNS: Final = frozenset({"look", "glance", "scan", "peek", "reading", "readings", "sweep"})
OBSTACLE_NOUNS: Final = frozenset({
    "obstacle", "obstacles", "clearance", "path", "way", "collision", "collisions", "walls", "wall",
    "surroundings", "hazards", "hazard", "clear", "free",
})
FORWARD_WORDS: Final = frozenset({"forward", "forwards", "ahead", "straight", "onward", "onwards", "fwd", "on"})
BACKWARD_WORDS: Final = frozenset({"backward", "backwards", "reverse", "astern"})
NEGATIONS: Final = frozenset({"not", "don't", "dont", "never", "no", "without", "avoid", "nor"})
SLOW_WORDS: Final = frozenset({"slowly", "slow", "carefully", "gently", "cautiously", "slowish", "leisurely", "gingerly"})
FAST_WORDS: Final = frozenset({"fast", "quickly", "full", "max", "maximum", "top", "flank", "rapidly"})
SEQUENCE_FILLERS: Final = frozenset({
    "first", "firstly", "next", "finally", "lastly", "afterwards", "afterward", "subsequently", "also",
    "then", "and", "please", "now", "okay", "ok", "kindly", "just", "immediately", "straightaway",
})
# words that show the sentence is about piloting the vehicle
DOMAIN_HINTS: Final = frozenset(
    set(VERBS) - {"make", "do", "get", "take", "grab", "have", "keep", "come", "please", "now", "find", "run",
                  "record", "test", "picture", "image", "meet", "join", "sense", "watch", "listen", "film",
                  "study", "cover", "map"}
    | CANYON_NOUNS | set(OBJECT_NOUNS) - {"thing", "object", "objects", "target", "site", "float", "stone"}
    | set(COMPASS) - AMBIGUOUS_COMPASS
    | LEFT_WORDS | RIGHT_WORDS | FORWARD_WORDS - {"on", "straight"} | set(LENGTH_UNITS) - {"m", "mile"}
    | {"depth", "deeper", "metres", "meters", "degrees", "auv", "vehicle", "sub", "submarine", "robot",
       "seafloor", "seabed", "underwater", "ocean", "sea", "water", "dive", "photo", "picture", "heading",
       "bearing", "course"}
    | CAMERA_NOUNS | {"walk", "run", "uturn", "opposite", "around", "twice", "thrice", "back"}
)
# ordinary English words: never "corrected" into mission words
COMMON_WORDS: Final = frozenset("""
thinks thought reckons reckoned worried rang phoned called told said says asked reported happy tired
a an the to of in on at by for from with into onto toward towards through across along via over under
up down out off about around near past behind beyond between among and or but then after before
once when while until as so if is are be been being am was were it its it's i me my we us our you your
he she they them their this that these those there here what which who whom whose where why how
can could would should will shall may might must please let lets let's want wanted like need needs
some any all each every both few more most much many other another such own same than too very
just also still again ever even only quite rather really not no yes ok okay hey hi hello thanks
thank sorry now soon later today tomorrow yesterday time times way bit little lot small big large
long short high low new old good bad best worst great tiny huge slightly right left exactly roughly
approximately around about some number back side sure whole make made get go going gone went take
put set see seen show tell give let try use do does did done have has had having being say said
me myself yourself itself himself herself ourselves themselves me mine yours hers ours theirs
degree degrees metre metres meter meters mark point sandwich poem joke story weather pizza coffee
song music dinner lunch breakfast email letter homework essay bed cake tea order draw paint sing dance
capital france president stock market price news recipe help thing things stuff something anything
everything nothing another one two three four five six seven eight nine ten deep deeper shallow
until unless where's what's stop halt wait follow away from ram crash smash hit collide bump strike
cheers thanks guess think mind basically maybe well usual yesterday earlier minute minutes second seconds
hour hours line lines round book books booked possible possibly flight flights sank sunk went came
took saw found couple standoff keeping staying exceeding exceed going hold holding remain remaining shop store
abandoned sunken rusting rusty nearest closest who's how's that's there's i'm you're we're they're can't won't don't
doesn't isn't aren't wasn't weren't shouldn't couldn't wouldn't
hard soft easy gentle sharp steady slight tight wide narrow quick nose tail bow stern others other went gone
reckon suppose hope wish fancy lets mum dad call remind plus minus times equals sample samples drill decide
whatever choice yours control bit lot lots ready chance trouble route length whole part half full
current currents direction pace water open tad smidge touch spot place point moment opportunity while
beeline tracks haste kind dear wondering able chance think morning afternoon evening
pattern patterns transect transects mosaic coverage
""".split())
# more ordinary English words, one edit away from a mission word ('step' is not 'stop', 'none' not 'nine',
# 'against' not 'again', 'mission' not 'million', 'hint' not 'hit'): the speller never changes them. They
# are only protected, not given a meaning: a thing among them that the scene lacks ('the tree') is still
# asked about by name
ENGLISH_WORDS: Final = frozenset("""
distance distances closely circles orbits sweeps loops laps legs passes rounds visibility murky shelf shoal silt
sandy muddy steadily safely smoothly precisely elevation margin buffer interval footage hover loiter pause resume
abort cancel ahead battery batteries sonar strobe propeller tanker ferry yacht kayak canoe slope ridge valley
able about above accept across act action add address after again against age agree ahead aim air allow almost
alone along already although always amount angle animal answer anyone apart appear area argue arm army arrive
art ask asleep attempt avoid awake bag ball band banks bar bare bark barn bat bath beach beam bean bear beat
bed bee beer bell belt bend bent best bet big bill bird bit bite black blade blind block blow blue board body
bold bolt bone book boot bore born boss both bottle bound bowl box brain brake branch brave bread break breath
brick bridge brief bright bring broad broke brown brush buck build bulk bull bunch burn burst bush busy butter
button buy cab cage cake call calm camp cap car card care cargo carpet cart case cash cast cat catch cause
cave cell chain chair chalk chance change chart chase cheap check chest chief child chip choice church circuit
city claim class clean clear clerk click cliff climb clock close cloth club coach coal coast coat code coin
cold comb come cook cool cope copy cord core corn corner cost couch count court cover cow crack craft crane
crash crawl cream crew crop cross crowd crown cry cup cure curl curve cut cycle dam damp dare dark dash data
date dawn day dead deal dear debt decide deck deed deep deer delay deny desk dial diet dig dim dine dip dirt
dish disk dive diver divers dock doll door dose dot dove down drag drain draw dream dress drift drill drink
drip drop drum dry duck dull dust duty each ear earn earth ease east easy edge egg else empty end enemy enjoy
enough enter equal error even event ever exact exam exit expect eye face fact fade fail fair fall false fame
fan fare farm fast fat fault fear feed feel fell felt fence few field fight file fill film final find fine
fire firm fish fist fit fix flag flame flash flat fleet flesh flight float flock flood flow flower fly foam
fog fold folk food fool foot force fork form fort frame free fresh friend front frost fruit fuel full fun fund
fur fuse gain game gang gap gas gate gather gear gents gift girl give glad glass glove glow glue goal gold
golf gone good grab grade grain grand grant grass grave gravel gray great green grey grid grin grip ground
group grow guard guess guest guide gulf gun habit hair half hall hand handle hang happen happy hard harm hat
hate haul head heal heap hear heart heat heavy heel hell help herb herd hide high hill hint hire hold hole
holy home hook hope horn horse host hot house huge hull hunt hurry hurt ice idea idle inch ink iron item jam
jar jaw job join joint joke judge juice jump just keel keen key kick kid kill kind king kiss kit knee knife
knock knot know lab lace lack lad ladder lady lake lamb lamp land lane lap large last late laugh law lawn lay
lazy lead leaf lean leap learn least leave left leg lend lens less lesson let level lid lie life lift light
like limb limit line linger link lip list live load loan lock log lone long look loop loose lord lose loss
lost loud love low luck lump lunch mad mail main make male mall man map mark mass mat match mate meal mean
meat meet melt member mend mess metal mild mile milk mill mind mine miss mission missions mist mix mode model
mood moon more most motor mount mouse mouth move much mud mug nail name narrow navy near neat neck need nest
net never new news nice night node noise none noon norm nose note noun oak odd off offer oil old once only
open order other out oven own pace pack page pain paint pair pale palm pan panel park part party pass past
path pay peak pen pet pick piece pile pin pine pink pipe pit pitch place plain plan plane plans plant plate
play plot plug plus pole pond pool poor pop port post pot pour power press previous price pride print prize
probe pull pump pure push put quest quick quiet quite race rack rail rain raise ramp range rank rare rate raw
ray reach read real rear rent rest rice rich ride rig right rim ring rings rise risk road roar rock rocky rod
role roll roof room root rope rose rough round route row rub rude rule run rush rust sack safe sail salt same
sand save saw scale scan scar scene school score sea seal seat seed seek seem sell send sense set shade shadow
shake shall shape share sharp sheet shelf shell shift shine ship shirt shock shoe shoot shop shore short shot
shout show shut sick side sign silk silly sing sink sir sit site size skin sky slide slim slip slope slot slow
small smell smile smoke snake snow soap sock soft soil soldier sole solid song soon sore sort soul sound soup
sour south space spare speak speed spell spend spin spot spray spread spring square stack staff stage stair
stake stamp stand star start state stay steal steam steel steep stem step stick stiff still stock stone stool
store storm story stove strap straw stream street strip stroke strong stuck study stuff style such suit sum
sun sure swap sweep sweet swell swim swing switch table tag tail tale talk tall tank tap tape task taste tax
team tear tell tend tent term test text thank thick thin thing think throw tick tide tides tie tight tile time
tin tip tire title toe ton tone tool tooth top torch total touch tour town toy track trade trail train tram
trap tray treat tree trial trick trip truck true trust truth try tube tune turn twin type ugly unit upon urge
use vain van vast verb view visit voice vote wage wait wake walk wall want war warm warn wash waste watch wave
way weak wear week weigh well west wet wheel whip white whole wide wife wild will win wind wine wing wipe wire
wise wish wood wool word work world worm worry wrap yard year yell young zone
chat alter thereof trawler
""".split())
# words that mark a request as off-topic when no vehicle verb is present
OFFTOPIC_WORDS: Final = frozenset({
    "poem", "joke", "sandwich", "pizza", "song", "weather", "homework", "recipe", "email", "story", "essay",
    "coffee", "tea", "dinner", "lunch", "breakfast", "capital", "president", "stock", "news", "movie", "film",
    "book", "taxi", "flight", "hotel", "password", "code", "program", "game", "football", "cake",
})
