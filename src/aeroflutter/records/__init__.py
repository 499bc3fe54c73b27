"""Plain-data records of solved cases: the JSON objects of the JSON contract and the
curves a plot needs. Studies compute them, the report renders them; both sit above."""
