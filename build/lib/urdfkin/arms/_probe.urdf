<robot name="probe"><link name="a"/></robot>
