<Parameter name="Catena" type="int" value="1"/>
