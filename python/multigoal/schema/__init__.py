"""The plan file's schema: ``plan-1.schema.json`` (JSON Schema 2020-12, ``multigoal/plan@1``) and
:mod:`.plan1`, a validator of the same rules written out by hand that runs in linear time."""
